#pragma once

// Residuals of the path problem. Ceres minimises 1/2 sum r^2; every residual
// here is chosen so that sum r^2 is the quantity named, never its half.

#include <ceres/manifold.h>
#include <ceres/sized_cost_function.h>

#include <vector>

#include "nn_sa/penalty_network.h"
#include "problems/problem.h"
#include "solvers/constraints/constraint_set.h"
#include "solvers/search/face_assignment.h"

namespace bladepath::ceres_backend {

// r = P_{i+1} - P_i, so sum |r|^2 over segments is E_l. Stateless: one
// instance serves every segment.
class SegmentCost final : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
};

// Mutable state shared by the feasibility residuals; the solver changes it
// between Ceres runs (continuation stages, face re-assignment).
// faces[i].held: outside mode, an active waypoint (see ConstraintRowCost).
struct PenaltyState {
  double sqrt_weight = 1.0;
  // false: the robot's rows (ConstraintRowCost) are zero, see Continue.
  bool robot_rows = true;
  search::FaceAssignment faces;
};

// Rows first_row .. first_row + num_rows - 1 of a constraint set, all on
// the same waypoints (the parameter blocks), as penalty residuals. With v a
// row's distance outside its bounds and n = max(|grad g|, kMinFaceGradient),
// r = sqrt(w) v / n, about the metres the waypoints must move, so that one
// weight serves every set; its Jacobian is the exact derivative of the
// quotient, grad g / n - v H grad g / n^3 (zero below the floor). An
// inequality row is a hinge, zero inside its bounds. An equality row is
// two-sided: the face set's held waypoints and assigned faces, where a hinge
// would give Gauss-Newton no curvature on its flat side (LM then alternates
// between stepping deep inside and rejecting the step); Continue releases
// held waypoints the penalty pulls in from outside. A `robot` row is zero
// while PenaltyState::robot_rows is false.
class ConstraintRowCost final : public ceres::CostFunction {
 public:
  ConstraintRowCost(const constraints::ConstraintSet* set, int first_row,
                    int num_rows, const PenaltyState* state, bool robot);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

  // The first waypoint the rows read.
  int first_waypoint() const { return set_->first_waypoint(first_row_); }
  // Evaluates the rows at `path` ahead of Ceres (RowPrepass, on a worker):
  // the next Evaluate at those same points reads them instead of calling
  // the set, so each row still sees one call per Ceres evaluation.
  void Prepare(const Eigen::Ref<const Path>& path) const;

 private:
  template <int kSpan>
  bool EvaluateRows(double const* const* parameters, double* residuals,
                    double** jacobians) const;
  bool RobotRowsOff() const { return robot_ && !state_->robot_rows; }

  const constraints::ConstraintSet* set_;
  int first_row_;
  const PenaltyState* state_;
  bool robot_;
  // Prepare's rows, their points, and whether Evaluate may still read them.
  mutable std::vector<constraints::RowEval> prepared_;
  mutable Vec3 prepared_at_[2];
  mutable bool prepared_fresh_ = false;
};

// The distance (m) `path` lies outside row `row` of `set`: |v| / |grad g|,
// as ConstraintRowCost measures it.
double RowDistance(const constraints::ConstraintSet& set, int row,
                   const Eigen::Ref<const Path>& path);

// Energy mode: r = sqrt(C(P)) with C the seed's penalty network output, so
// sum r^2 = E_c. dr/dP = grad C / (2 sqrt C).
class NetworkPenaltyCost final : public ceres::SizedCostFunction<1, 3> {
 public:
  NetworkPenaltyCost(const nn_sa::PenaltyNetwork* network,
                     const nn_sa::Temperatures* temperatures)
      : network_(network), temperatures_(temperatures) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const nn_sa::PenaltyNetwork* network_;
  const nn_sa::Temperatures* temperatures_;
};

// Keeps a waypoint on the surface F = 0 of one face: Plus steps in the
// tangent plane, then returns to the surface by Newton along grad F. The
// tangent basis T(x) is orthonormal, so PlusJacobian = T and Minus = T^T.
class FaceManifold final : public ceres::Manifold {
 public:
  explicit FaceManifold(const Face* face) : face_(face) {}
  int AmbientSize() const override { return 3; }
  int TangentSize() const override { return 2; }
  bool Plus(const double* x, const double* delta,
            double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x,
             double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

  // x moved onto the surface by Newton along grad F.
  Vec3 ToSurface(Vec3 x) const;

 private:
  // Columns: an orthonormal basis of the tangent plane at x.
  Eigen::Matrix<double, 3, 2> Tangent(const double* x) const;
  const Face* face_;
};

}  // namespace bladepath::ceres_backend
