#pragma once

#include <utility>
#include <vector>

#include "problems/types.h"
#include "solvers/constraints/constraint_set.h"
#include "solvers/constraints/face.h"

namespace bladepath::ipopt {

using ConstraintRow = constraints::FaceRow;

// The path problem as a list of constraint sets (constraint_set.h), in
// Ipopt's terms but free of Ipopt so that its derivatives can be tested on
// their own. The face constraint (constraints::FaceSet) is the first set.
// Variables: x = (P_1, ..., P_{N-2}), 3 per free waypoint.
// Objective: E_l = sum_{i=0}^{N-2} |P_{i+1} - P_i|^2 with P_0, P_{N-1} fixed.
// Rows: the sets' rows, set by set; a row has 3 Jacobian entries per free
// waypoint it reads.
class PathNlp {
 public:
  // `workers`: evaluate the rows on the pooled worker threads
  // (problems/parallel.h), each on constraints::RowWorker's worker; each row is
  // still evaluated once per call, in the same order of calls, so the values
  // are the same for any thread count (constraints::RowsOnWorkers says where it
  // pays).
  PathNlp(const Vec3& start, const Vec3& goal, int num_waypoints,
          constraints::ConstraintList sets, bool workers = false);

  int num_waypoints() const { return num_waypoints_; }
  int num_variables() const { return 3 * (num_waypoints_ - 2); }
  int num_constraints() const { return num_rows_; }
  int jacobian_nnz() const { return nnz_; }
  // Lower triangle: 6 per diagonal 3x3 block, 3 per sub-diagonal block (9
  // when a set couples neighbouring waypoints).
  int hessian_nnz() const {
    return 6 * (num_waypoints_ - 2) + sub_nnz() * (num_waypoints_ - 3);
  }

  // Infinity as Ipopt understands it (nlp_{lower,upper}_bound_inf default).
  static constexpr double kInfinity = constraints::kInfinity;

  double Objective(const double* x) const;
  void Gradient(const double* x, double* grad) const;
  void Constraints(const double* x, double* g) const;
  void ConstraintBounds(double* lower, double* upper) const;
  void JacobianStructure(int* rows, int* cols) const;
  void JacobianValues(const double* x, double* values) const;
  void HessianStructure(int* rows, int* cols) const;
  // obj_factor * Hess(E_l) + sum_r lambda_r Hess(g_r), lower triangle.
  void HessianValues(const double* x, double obj_factor, const double* lambda,
                     double* values) const;

 private:
  // Waypoint i (0..N-1) of the full path, fixed ends included.
  Vec3 Point(const double* x, int i) const;
  bool is_free(int i) const { return i >= 1 && i <= num_waypoints_ - 2; }
  int sub_nnz() const { return full_sub_blocks_ ? 9 : 3; }
  // Row `row` of `set` at x.
  constraints::RowEval EvaluateSetRow(const constraints::ConstraintSet& set,
                                      int row, const double* x,
                                      bool derivatives) const;
  // Every row of every set at x, set by set, into rows_ (on the workers
  // where workers_): with `lambda`, only the rows of sets with a Hessian and
  // a nonzero multiplier.
  void EvaluateRows(const double* x, bool derivatives,
                    const double* lambda) const;
  // `set`'s rows times their multipliers `lambda`, added to the diagonal
  // blocks `diag` and the blocks below them `sub` (k + 1, k); `rows` the
  // set's evaluated rows.
  void AddSetHessian(const constraints::ConstraintSet& set,
                     const constraints::RowEval* rows, const double* lambda,
                     std::vector<Mat3>* diag, std::vector<Mat3>* sub) const;

  Vec3 start_;
  Vec3 goal_;
  int num_waypoints_;
  constraints::ConstraintList sets_;
  int num_rows_ = 0;
  int nnz_ = 0;
  bool full_sub_blocks_ = false;
  bool workers_ = false;
  // Per global row: its set and row index, and its last evaluation.
  std::vector<std::pair<const constraints::ConstraintSet*, int>> index_;
  mutable std::vector<constraints::RowEval> rows_;
};

}  // namespace bladepath::ipopt
