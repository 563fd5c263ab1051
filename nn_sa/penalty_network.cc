#include "nn_sa/penalty_network.h"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace bladepath::nn_sa {

double Sigmoid(double u, double temperature) {
  // exp overflows to +inf for very negative u / T, giving exactly 0: no NaN.
  return 1.0 / (1.0 + std::exp(-u / temperature));
}

double SigmoidDerivative(double u, double temperature) {
  const double f = Sigmoid(u, temperature);
  return f * (1.0 - f) / temperature;
}

PenaltyNetwork::PenaltyNetwork(const Solid& solid)
    : PenaltyNetwork(solid, -(solid.num_faces() - 0.5)) {}

PenaltyNetwork::PenaltyNetwork(const Solid& solid, double theta_i)
    : solid_(&solid), theta_i_(theta_i) {}

NetworkValues PenaltyNetwork::Forward(const Vec3& p,
                                      const Temperatures& t) const {
  const int m_count = num_faces();
  NetworkValues v;
  v.interlayer_input.resize(m_count);
  v.interlayer_output.resize(m_count);
  v.output_input = theta_i_;
  for (int m = 0; m < m_count; ++m) {
    v.interlayer_input[m] = solid_->face(m).Value(p);  // weights 1
    v.interlayer_output[m] = Sigmoid(v.interlayer_input[m], t.faces[m]);
    v.output_input += v.interlayer_output[m];
  }
  v.penalty = Sigmoid(v.output_input, t.output);
  return v;
}

double PenaltyNetwork::Penalty(const Vec3& p, const Temperatures& t) const {
  double i_o = theta_i_;
  for (int m = 0; m < num_faces(); ++m) {
    i_o += Sigmoid(solid_->face(m).Value(p), t.faces[m]);
  }
  return Sigmoid(i_o, t.output);
}

Vec3 PenaltyNetwork::PenaltyGradient(const Vec3& p,
                                     const Temperatures& t) const {
  Vec3 g;
  PenaltyAndGradient(p, t, &g);
  return g;
}

double PenaltyNetwork::PenaltyAndGradient(const Vec3& p, const Temperatures& t,
                                          Vec3* gradient) const {
  double i_o = theta_i_;
  Vec3 inner = Vec3::Zero();  // sum_m f'(I_m; T_m) grad F_m
  for (int m = 0; m < num_faces(); ++m) {
    const Face& face = solid_->face(m);
    const double tm = t.faces[m];
    const double o_m = Sigmoid(face.Value(p), tm);
    i_o += o_m;
    const double d_m = o_m * (1.0 - o_m) / tm;
    if (d_m != 0.0) inner += d_m * face.Gradient(p);
  }
  const double c = Sigmoid(i_o, t.output);
  *gradient = (c * (1.0 - c) / t.output) * inner;
  return c;
}

Mat3 PenaltyNetwork::PenaltyStiffness(const Vec3& p,
                                      const Temperatures& t) const {
  // C = f(I_o), I_o = sum_m f(F_m) + theta_I, with f' = f (1 - f) / T and
  // f'' = f' (1 - 2 f) / T:
  //   d2C = f''(I_o) g g^T + f'(I_o) sum_m [f''(F_m) dF dF^T + f'(F_m) d2F].
  double i_o = theta_i_;
  Vec3 g = Vec3::Zero();
  Mat3 inner = Mat3::Zero();
  for (int m = 0; m < num_faces(); ++m) {
    const Face& face = solid_->face(m);
    const double tm = t.faces[m];
    const double o_m = Sigmoid(face.Value(p), tm);
    i_o += o_m;
    const double d1 = o_m * (1.0 - o_m) / tm;
    if (d1 == 0.0) continue;
    const double d2 = d1 * (1.0 - 2.0 * o_m) / tm;
    const Vec3 df = face.Gradient(p);
    g += d1 * df;
    inner += d2 * df * df.transpose() + d1 * face.Hessian(p);
  }
  const double c = Sigmoid(i_o, t.output);
  const double c1 = c * (1.0 - c) / t.output;
  const double c2 = c1 * (1.0 - 2.0 * c) / t.output;
  const Mat3 h = c2 * g * g.transpose() + c1 * inner;
  Eigen::SelfAdjointEigenSolver<Mat3> eig;
  eig.computeDirect(h);
  const Vec3 lambda = eig.eigenvalues().cwiseMax(0.0);
  return eig.eigenvectors() * lambda.asDiagonal() *
         eig.eigenvectors().transpose();
}

bool PenaltyNetwork::Inside(const Vec3& p) const {
  for (int m = 0; m < num_faces(); ++m) {
    if (!(solid_->face(m).Value(p) > 0.0)) return false;
  }
  return true;
}

}  // namespace bladepath::nn_sa
