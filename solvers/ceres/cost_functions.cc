#include "solvers/ceres/cost_functions.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "solvers/ceres/ceres_internal.h"

namespace bladepath::ceres_backend {

bool SegmentCost::Evaluate(double const* const* parameters, double* residuals,
                           double** jacobians) const {
  const double* p0 = parameters[0];
  const double* p1 = parameters[1];
  for (int k = 0; k < 3; ++k) residuals[k] = p1[k] - p0[k];
  if (jacobians != nullptr) {
    for (int b = 0; b < 2; ++b) {
      if (jacobians[b] == nullptr) continue;
      const double sign = b == 0 ? -1.0 : 1.0;
      std::fill(jacobians[b], jacobians[b] + 9, 0.0);
      for (int k = 0; k < 3; ++k) jacobians[b][4 * k] = sign;  // row-major
    }
  }
  return true;
}

ConstraintRowCost::ConstraintRowCost(const constraints::ConstraintSet* set,
                                     int first_row, int num_rows,
                                     const PenaltyState* state, bool robot)
    : set_(set), first_row_(first_row), state_(state), robot_(robot) {
  set_num_residuals(num_rows);
  for (int u = 0; u < set->span(); ++u) {
    mutable_parameter_block_sizes()->push_back(3);
  }
}

bool ConstraintRowCost::Evaluate(double const* const* parameters,
                                 double* residuals, double** jacobians) const {
  return set_->span() == 1 ? EvaluateRows<1>(parameters, residuals, jacobians)
                           : EvaluateRows<2>(parameters, residuals, jacobians);
}

// Fixed sizes: a span-1 row's arithmetic is that of Vec3 and Mat3.
template <int kSpan>
bool ConstraintRowCost::EvaluateRows(double const* const* parameters,
                                     double* residuals,
                                     double** jacobians) const {
  using Vec = Eigen::Matrix<double, 3 * kSpan, 1>;
  using Mat = Eigen::Matrix<double, 3 * kSpan, 3 * kSpan>;
  const bool off = RobotRowsOff();
  Vec3 points[2];
  for (int u = 0; u < kSpan; ++u) {
    points[u] = Vec3(parameters[u][0], parameters[u][1], parameters[u][2]);
  }
  // Prepare's rows hold where the points are bitwise those it read.
  bool prepared = prepared_fresh_;
  for (int u = 0; u < kSpan && prepared; ++u) {
    prepared = std::memcmp(points[u].data(), prepared_at_[u].data(),
                           sizeof(double) * 3) == 0;
  }
  prepared_fresh_ = false;
  const double s = state_->sqrt_weight;
  bool finite = true;
  for (int k = 0; k < num_residuals(); ++k) {
    const int row = first_row_ + k;
    Vec d = Vec::Zero();
    residuals[k] = 0.0;
    if (!off) {
      const constraints::RowEval e =
          prepared ? prepared_[k] : set_->Evaluate(row, points, true);
      // An equality row's v = g - bound carries a NaN g to the residual.
      const bool equality = set_->lower(row) == set_->upper(row);
      const double v = equality
                           ? e.value - set_->upper(row)
                           : constraints::RowViolation(*set_, row, e.value);
      if (v != 0.0 || equality) {
        const Vec g = e.gradient.template head<3 * kSpan>();
        const double n = g.norm();
        if (n < kMinFaceGradient) {
          residuals[k] = s * (v / kMinFaceGradient);
        } else {
          residuals[k] = s * (v / n);
          const Mat h =
              e.hessian.template topLeftCorner<3 * kSpan, 3 * kSpan>();
          d = g / n - (v / (n * n * n)) * (h * g);
        }
      }
    }
    finite = finite && std::isfinite(residuals[k]);
    if (jacobians == nullptr) continue;
    for (int u = 0; u < kSpan; ++u) {
      if (jacobians[u] == nullptr) continue;
      for (int c = 0; c < 3; ++c) jacobians[u][3 * k + c] = s * d[3 * u + c];
    }
  }
  return finite;
}

void ConstraintRowCost::Prepare(const Eigen::Ref<const Path>& path) const {
  prepared_fresh_ = false;
  if (RobotRowsOff()) return;
  const int first = first_waypoint();
  for (int u = 0; u < set_->span(); ++u) {
    prepared_at_[u] = path.row(first + u).transpose();
  }
  prepared_.resize(num_residuals());
  for (int k = 0; k < num_residuals(); ++k) {
    prepared_[k] = set_->Evaluate(first_row_ + k, prepared_at_, true);
  }
  prepared_fresh_ = true;
}

double RowDistance(const constraints::ConstraintSet& set, int row,
                   const Eigen::Ref<const Path>& path) {
  const int first = set.first_waypoint(row);
  Vec3 points[2];
  for (int u = 0; u < set.span(); ++u) {
    points[u] = path.row(first + u).transpose();
  }
  const constraints::RowEval e = set.Evaluate(row, points, true);
  const double v = constraints::RowViolation(set, row, e.value);
  const double norm = e.gradient.head(3 * set.span()).norm();
  return v == 0.0 ? 0.0 : std::abs(v) / norm;
}

bool NetworkPenaltyCost::Evaluate(double const* const* parameters,
                                  double* residuals, double** jacobians) const {
  const Vec3 p(parameters[0][0], parameters[0][1], parameters[0][2]);
  const double c = network_->Penalty(p, *temperatures_);
  const double root = std::sqrt(std::max(c, 0.0));
  residuals[0] = root;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    // C underflows to 0 far outside; there d sqrt(C)/dp -> 0 as well.
    Vec3 g = Vec3::Zero();
    if (root > 0.0)
      g = network_->PenaltyGradient(p, *temperatures_) / (2.0 * root);
    for (int k = 0; k < 3; ++k) jacobians[0][k] = g[k];
  }
  return std::isfinite(residuals[0]);
}

Eigen::Matrix<double, 3, 2> FaceManifold::Tangent(const double* x) const {
  const Vec3 g = face_->Gradient(Vec3(x[0], x[1], x[2]));
  const Vec3 n = g.normalized();
  int axis = 0;
  n.cwiseAbs().minCoeff(&axis);
  const Vec3 t1 = n.cross(Vec3::Unit(axis)).normalized();
  const Vec3 t2 = n.cross(t1);
  Eigen::Matrix<double, 3, 2> t;
  t.col(0) = t1;
  t.col(1) = t2;
  return t;
}

Vec3 FaceManifold::ToSurface(Vec3 q) const {
  return ProjectAlongGradient(*face_, q);
}

bool FaceManifold::Plus(const double* x, const double* delta,
                        double* x_plus_delta) const {
  const Vec3 q = ToSurface(Vec3(x[0], x[1], x[2]) +
                           Tangent(x) * Eigen::Vector2d(delta[0], delta[1]));
  for (int k = 0; k < 3; ++k) x_plus_delta[k] = q[k];
  return q.allFinite();
}

bool FaceManifold::PlusJacobian(const double* x, double* jacobian) const {
  const Eigen::Matrix<double, 3, 2> t = Tangent(x);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 2; ++c) jacobian[2 * r + c] = t(r, c);
  }
  return true;
}

bool FaceManifold::Minus(const double* y, const double* x,
                         double* y_minus_x) const {
  const Eigen::Vector2d d = Tangent(x).transpose() *
                            (Vec3(y[0], y[1], y[2]) - Vec3(x[0], x[1], x[2]));
  y_minus_x[0] = d[0];
  y_minus_x[1] = d[1];
  return true;
}

bool FaceManifold::MinusJacobian(const double* x, double* jacobian) const {
  const Eigen::Matrix<double, 3, 2> t = Tangent(x);
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) jacobian[3 * r + c] = t(c, r);
  }
  return true;
}

}  // namespace bladepath::ceres_backend
