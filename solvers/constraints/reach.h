#pragma once

#include <optional>

#include "solvers/constraints/constraint_set.h"

namespace bladepath::constraints {

// The robot's reach: one row per step i (waypoints i, i+1),
// g = |P_{i+1} - P_i|^2 / step_max^2 in [(step_min / step_max)^2, 1].
// Scaled by step_max^2 so that a constraint tolerance of 1e-12 on g is a
// relative 5e-13 on the step, well inside kStepTolerance. Judged by
// max_step and min_step.
class ReachSet final : public ConstraintSet {
 public:
  ReachSet(int num_waypoints, double step_max, std::optional<double> step_min);
  std::string name() const override { return "reach"; }
  std::string metric() const override { return "max_step, min_step"; }
  int num_rows() const override { return num_waypoints_ - 1; }
  int span() const override { return 2; }
  int first_waypoint(int row) const override { return row; }
  double lower(int /*row*/) const override { return lower_; }
  double upper(int /*row*/) const override { return 1.0; }
  RowEval Evaluate(int row, const Vec3* points,
                   bool derivatives) const override;

 private:
  int num_waypoints_;
  double inv_step_max_sq_;
  double lower_;
};

}  // namespace bladepath::constraints
