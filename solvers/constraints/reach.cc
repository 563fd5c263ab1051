#include "solvers/constraints/reach.h"

#include <stdexcept>

namespace bladepath::constraints {

ReachSet::ReachSet(int num_waypoints, double step_max,
                   std::optional<double> step_min)
    : num_waypoints_(num_waypoints),
      inv_step_max_sq_(1.0 / (step_max * step_max)),
      lower_(step_min && *step_min > 0.0
                 ? (*step_min / step_max) * (*step_min / step_max)
                 : -kInfinity) {
  if (num_waypoints < 2 || !(step_max > 0.0)) {
    throw std::invalid_argument("ReachSet: N < 2 or step_max <= 0");
  }
}

RowEval ReachSet::Evaluate(int /*row*/, const Vec3* points,
                           bool derivatives) const {
  const Vec3 d = points[1] - points[0];
  RowEval e;
  e.value = d.squaredNorm() * inv_step_max_sq_;
  if (!derivatives) return e;
  const Vec3 g = 2.0 * inv_step_max_sq_ * d;
  e.gradient.head<3>() = -g;
  e.gradient.tail<3>() = g;
  const Mat3 h = 2.0 * inv_step_max_sq_ * Mat3::Identity();
  e.hessian.topLeftCorner<3, 3>() = h;
  e.hessian.bottomRightCorner<3, 3>() = h;
  e.hessian.topRightCorner<3, 3>() = -h;
  e.hessian.bottomLeftCorner<3, 3>() = -h;
  return e;
}

}  // namespace bladepath::constraints
