#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>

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
  // Asked before every step of a multi-step Advance (a time limit must not
  // wait for a whole loop at large N): when it returns true, Advance ends
  // early with the flow's state at that time, and stopped() is set.
  void set_stop(std::function<bool()> stop) { stop_ = std::move(stop); }
  bool stopped() const { return stopped_; }

 protected:
  long evaluations_ = 0;
  std::function<bool()> stop_;
  bool stopped_ = false;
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

// MATLAB's ode45 (Shampine & Reichelt 1997, "The MATLAB ODE Suite"), one
// call per Advance over [0, duration]: Dormand-Prince 5(4) with FSAL, the
// error of a step the worst single component of |err_i| / max(|y_i|,
// |ynew_i|, AbsTol/RelTol), accepted when it is at most RelTol; MATLAB's
// initial step, MaxStep default (a tenth of the span), step factors and the
// stretch of the last step onto the end point. Refine only adds interpolated
// output rows between steps, so the end state, all a loop keeps, is the last
// step's own solution.
class Ode45Integrator final : public Integrator {
 public:
  struct Options {
    double rel_tol = 1e-3;  // MATLAB's RelTol default
    double abs_tol = 1e-6;  // MATLAB's AbsTol default
    double max_step = 0.0;  // MaxStep; 0: MATLAB's default, duration / 10
  };
  Ode45Integrator() = default;
  explicit Ode45Integrator(const Options& options) : options_(options) {}
  std::string name() const override { return "ode45"; }
  bool Advance(const PathRhs& f, double duration, Path* x) override;
  // MATLAB's statistics: successful steps and failed attempts, summed.
  long steps() const { return steps_; }
  long failed_steps() const { return failed_; }

 private:
  Options options_;
  long steps_ = 0;
  long failed_ = 0;
  Path k_[7];
  Path stage_, next_;
};

}  // namespace bladepath::nn_sa
