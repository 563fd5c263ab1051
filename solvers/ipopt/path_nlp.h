#pragma once

#include <vector>

#include "problems/solid.h"
#include "solvers/constraints/constraint_set.h"

namespace bladepath::ipopt {

// One smooth constraint on one waypoint: a bound on F_face(P_waypoint).
struct ConstraintRow {
  enum class Kind {
    kAtMost,   // F <= 0: outside this face ("outside" mode)
    kEqual,    // F = 0: on this face's surface
    kAtLeast,  // F >= 0: within this face ("on_surface" guards)
  };
  int waypoint = 0;  // 1..N-2
  int face = 0;
  Kind kind = Kind::kAtMost;
};

// The path problem with a fixed set of face constraints, in Ipopt's terms but
// free of Ipopt so that its derivatives can be tested on their own.
// Variables: x = (P_1, ..., P_{N-2}), 3 per free waypoint.
// Objective: E_l = sum_{i=0}^{N-2} |P_{i+1} - P_i|^2 with P_0, P_{N-1} fixed.
// Rows must be sorted by waypoint (the Jacobian is then row-ordered).
// The rows of `sets` (constraint_set.h) follow the face rows, set by set;
// a set's Jacobian has 3 entries per free waypoint its row reads.
class PathNlp {
 public:
  PathNlp(const Solid& solid, const Vec3& start, const Vec3& goal,
          int num_waypoints, std::vector<ConstraintRow> rows,
          constraints::ConstraintList sets = {});

  int num_waypoints() const { return num_waypoints_; }
  int num_variables() const { return 3 * (num_waypoints_ - 2); }
  int num_constraints() const {
    return static_cast<int>(rows_.size()) + num_set_rows_;
  }
  const std::vector<ConstraintRow>& rows() const { return rows_; }
  const constraints::ConstraintList& sets() const { return sets_; }
  // Three entries (x, y, z of the row's waypoint) per face row.
  int jacobian_nnz() const {
    return 3 * static_cast<int>(rows_.size()) + set_nnz_;
  }
  // Lower triangle: 6 per diagonal 3x3 block, 3 per sub-diagonal block (9
  // when a set couples neighbouring waypoints; without sets the structure
  // is the face rows' alone).
  int hessian_nnz() const {
    return 6 * (num_waypoints_ - 2) + sub_nnz() * (num_waypoints_ - 3);
  }

  // Infinity as Ipopt understands it (nlp_{lower,upper}_bound_inf default).
  static constexpr double kInfinity = 1e19;

  double Objective(const double* x) const;
  void Gradient(const double* x, double* grad) const;
  void Constraints(const double* x, double* g) const;
  void ConstraintBounds(double* lower, double* upper) const;
  void JacobianStructure(int* rows, int* cols) const;
  void JacobianValues(const double* x, double* values) const;
  void HessianStructure(int* rows, int* cols) const;
  // obj_factor * Hess(E_l) + sum_r lambda_r Hess(F_r) + the sets' rows'
  // lambda Hess(g), lower triangle.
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

  const Solid* solid_;
  Vec3 start_;
  Vec3 goal_;
  int num_waypoints_;
  std::vector<ConstraintRow> rows_;
  constraints::ConstraintList sets_;
  int num_set_rows_ = 0;
  int set_nnz_ = 0;
  bool full_sub_blocks_ = false;
};

}  // namespace bladepath::ipopt
