#pragma once

#include <Eigen/Core>

#include "problems/solid.h"

namespace bladepath::nn_sa {

// f(u; T) = 1 / (1 + exp(-u / T)), the seed's excitation function.
double Sigmoid(double u, double temperature);
// df/du = f (1 - f) / T.
double SigmoidDerivative(double u, double temperature);

struct Temperatures {
  double output = 1.0;    // T_0(t), output layer
  Eigen::VectorXd faces;  // T_m(t), Interlayer 2, one per face
};

// Everything the per-waypoint network computes, for inspection and traces.
struct NetworkValues {
  Eigen::VectorXd interlayer_input;   // I_m = F_m(p)
  Eigen::VectorXd interlayer_output;  // O_m = f(I_m; T_m)
  double output_input = 0.0;          // I_o = sum_m O_m + theta_I
  double penalty = 0.0;               // C = f(I_o; T_0)
};

// The penalty network of Section 2.2 over a solid's faces (all weights 1).
class PenaltyNetwork {
 public:
  // theta_I defaults to the classical -(M - 1/2).
  explicit PenaltyNetwork(const Solid& solid);
  PenaltyNetwork(const Solid& solid, double theta_i);

  double theta_i() const { return theta_i_; }
  int num_faces() const { return solid_->num_faces(); }
  const Solid& solid() const { return *solid_; }

  NetworkValues Forward(const Vec3& p, const Temperatures& t) const;
  double Penalty(const Vec3& p, const Temperatures& t) const;
  // dC/dp = f'(I_o; T_0) sum_m f'(I_m; T_m) grad F_m(p)  (eq. 11's last term).
  Vec3 PenaltyGradient(const Vec3& p, const Temperatures& t) const;
  // C and dC/dp in one pass without heap allocation (the flow's inner loop).
  double PenaltyAndGradient(const Vec3& p, const Temperatures& t,
                            Vec3* gradient) const;
  // The positive semi-definite part of d^2C/dp^2 (negative eigenvalues set
  // to 0): the stiffness a linearly implicit step treats implicitly.
  Mat3 PenaltyStiffness(const Vec3& p, const Temperatures& t) const;
  // The seed's inside test (Step two): every I_m = F_m(p) > 0.
  bool Inside(const Vec3& p) const;

 private:
  const Solid* solid_;
  double theta_i_;
};

}  // namespace bladepath::nn_sa
