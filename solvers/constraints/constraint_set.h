#pragma once

// A constraint set, after ifopt's ConstraintSet: a block of rows g(P) with
// bounds lo <= g <= hi that both local backends read from one list. Ipopt
// puts the rows into its NLP with their Jacobian and Hessian (PathNlp);
// Ceres turns each row into a penalty residual (cost_functions.h).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "problems/types.h"

namespace bladepath::constraints {

// Coordinates of the (at most two) consecutive waypoints a row reads.
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// One row at the waypoints it reads: g, dg/dP and d2g/dP2 over the 3 * span
// coordinates (the unused part of a span-1 row is zero).
struct RowEval {
  double value = 0.0;
  Vec6 gradient = Vec6::Zero();
  Mat6 hessian = Mat6::Zero();
};

class ConstraintSet {
 public:
  virtual ~ConstraintSet() = default;
  // The set's name, e.g. "reach".
  virtual std::string name() const = 0;
  // The shared metric (robot_metrics.h, metrics.h) that judges the set: a
  // solver's path keeps it when that metric does, whatever its own rows say.
  virtual std::string metric() const = 0;
  virtual int num_rows() const = 0;
  // Every row reads `span` (1 or 2) consecutive waypoints, starting at
  // first_waypoint(row) (0..N-1; the fixed ends may be among them).
  virtual int span() const = 0;
  virtual int first_waypoint(int row) const = 0;
  virtual double lower(int row) const = 0;
  virtual double upper(int row) const = 0;
  // `points` holds the span's waypoints in order. With derivatives false,
  // only RowEval::value is filled.
  virtual RowEval Evaluate(int row, const Vec3* points,
                           bool derivatives) const = 0;
  // False where Evaluate always leaves RowEval::hessian zero (a Gauss-Newton
  // row): Ipopt's Hessian then skips the set instead of evaluating every
  // row with derivatives to add zeros.
  virtual bool has_hessian() const { return true; }
  // The discrete choices the rows were built with (clearance: a face per
  // row); a set rebuilt at another path with other choices is another NLP,
  // so a solver's outer loop is not done while they change.
  virtual std::vector<int> choices() const { return {}; }
  // Remakes the choices at `path` (the rows and their structure stay);
  // returns how many changed. For a solver that keeps its problem between
  // runs (Ceres's continuation).
  virtual int Update(const Eigen::Ref<const Path>& /*path*/) { return 0; }
};

using ConstraintList = std::vector<std::shared_ptr<ConstraintSet>>;

// A bound's infinity, as Ipopt reads it (nlp_{lower,upper}_bound_inf).
inline constexpr double kInfinity = 1e19;

// How far row `row` lies outside its bounds (0 inside), in the set's units.
inline double RowViolation(const ConstraintSet& set, int row, double value) {
  if (value > set.upper(row)) return value - set.upper(row);
  if (value < set.lower(row)) return value - set.lower(row);
  return 0.0;
}

}  // namespace bladepath::constraints
