#pragma once

#include <string>
#include <vector>

#include "problems/problem.h"
#include "problems/solid.h"
#include "solvers/constraints/constraint_set.h"
#include "solvers/search/face_assignment.h"

namespace bladepath::constraints {

// One face at one waypoint: a bound on F_face(P_waypoint).
struct FaceRow {
  enum class Kind {
    kAtMost,   // F <= 0: outside this face ("outside" mode)
    kEqual,    // F = 0: on this face's surface
    kAtLeast,  // F >= 0: within this face ("on_surface" guards)
  };
  int waypoint = 0;  // 1..N-2
  int face = 0;
  Kind kind = Kind::kAtMost;
};

// The face constraint of one face assignment (the disjunction "outside some
// face" made smooth, or "on the boundary"): one row per FaceRow, g = F, its
// exact gradient and Hessian. Judged by max_penetration ("outside") or
// max_surface_gap ("on_surface").
class FaceSet final : public ConstraintSet {
 public:
  FaceSet(const Solid& solid, Feasibility feasibility,
          std::vector<FaceRow> rows);
  // The rows of the assignment `faces`, for a solver that keeps one problem
  // while the assignment changes (Ceres's continuation): outside,
  // one row per free waypoint on its face, kEqual if held, else kAtMost;
  // on_surface, a row per face of the solid at each free waypoint, in face
  // order, kEqual on the assigned face and kAtLeast on the others. Entries
  // 0 and N-1 of `faces` (the fixed ends) are not read.
  FaceSet(const Solid& solid, Feasibility feasibility,
          const search::FaceAssignment& faces);
  // Rewrites the rows' faces and kinds for `faces`, as the constructor
  // above does; the rows' count and waypoints stay, so a problem built on
  // them stays valid. Throws std::invalid_argument if `faces` has another
  // number of waypoints.
  void Assign(const search::FaceAssignment& faces);
  std::string name() const override { return "face"; }
  std::string metric() const override;
  int num_rows() const override { return static_cast<int>(rows_.size()); }
  int span() const override { return 1; }
  int first_waypoint(int row) const override { return rows_[row].waypoint; }
  double lower(int row) const override;
  double upper(int row) const override;
  RowEval Evaluate(int row, const Vec3* points,
                   bool derivatives) const override;

 private:
  const Solid* solid_;
  Feasibility feasibility_;
  std::vector<FaceRow> rows_;
};

}  // namespace bladepath::constraints
