#pragma once

#include <functional>
#include <memory>
#include <string>

#include "problems/types.h"

namespace bladepath::nn_sa {

// dx/dt = f(x) over a path-shaped state (the seed's eqs. 11-12 are
// autonomous within one loop: temperatures and rules are frozen).
using PathRhs =
    std::function<void(const Eigen::Ref<const Path>&, Eigen::Ref<Path>)>;

// Advances x by time `duration` in place (the Runge-Kutta method of
// Section 3.1). Buffers are sized on the first call and reused.
class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // Returns false if the method could not keep its error control.
  virtual bool Advance(const PathRhs& f, double duration, Path* x) = 0;
  // Right-hand-side evaluations so far.
  long evaluations() const { return evaluations_; }

 protected:
  long evaluations_ = 0;
};

// Classical fixed-step fourth-order Runge-Kutta: `substeps` equal steps per
// Advance (1, the faithful default: one step per loop).
class Rk4Integrator final : public Integrator {
 public:
  explicit Rk4Integrator(int substeps = 1) : substeps_(substeps) {}
  std::string name() const override { return "rk4"; }
  // For the next Advance calls (the stability step control sets it per loop).
  void set_substeps(int substeps) { substeps_ = substeps; }
  bool Advance(const PathRhs& f, double duration, Path* x) override;

 private:
  bool Step(const PathRhs& f, double h, Path* x);
  int substeps_;
  Path k1_, k2_, k3_, k4_, stage_;
};

// Dormand-Prince 5(4) with embedded error control and FSAL, several
// sub-steps per Advance as the error demands.
class DormandPrince54Integrator final : public Integrator {
 public:
  struct Options {
    double rtol = 1e-6;
    double atol = 1e-9;
    int max_substeps = 100000;  // per Advance
  };
  DormandPrince54Integrator() = default;
  explicit DormandPrince54Integrator(const Options& options)
      : options_(options) {}
  std::string name() const override { return "dopri5"; }
  bool Advance(const PathRhs& f, double duration, Path* x) override;
  long rejected_steps() const { return rejected_; }

 private:
  Options options_;
  double h_ = 0.0;  // last accepted sub-step, carried to the next Advance
  long rejected_ = 0;
  Path k_[7];
  Path stage_, next_;
};

}  // namespace bladepath::nn_sa
