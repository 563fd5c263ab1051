#pragma once

#include <vector>

#include "problems/problem.h"
#include "solvers/ipopt/path_nlp.h"
#include "solvers/search/face_assignment.h"

namespace bladepath::ipopt {

// "Outside an intersection" is a disjunction: some F_m(P_i) <= 0. Face
// assignment makes it smooth: each free waypoint gets one face m(i) and the
// NLP bounds only F_{m(i)}(P_i). An outer loop re-assigns faces from the
// solution's multipliers until nothing changes (docs/ipopt.md).
// "outside": a held waypoint has F_m = 0 imposed as an equality (it starts
// on face m and, until its multiplier says otherwise, stays there). This
// keeps interior-point warm starts from being pushed off the surface.
using search::FaceAssignment;
using search::WaypointFace;

// The constraint rows of an assignment. "outside": one row per waypoint,
// F_m <= 0 (or = 0 if held). "on_surface": F_m = 0 and F_k >= 0 for every
// other face k near the waypoint of `path`, so that it lies on the boundary.
std::vector<ConstraintRow> BuildRows(const Solid& solid,
                                     const FaceAssignment& assignment,
                                     Feasibility feasibility,
                                     const Eigen::Ref<const Path>& path);

// An assignment for an arbitrary path (straight line, warm start): a waypoint
// inside the solid goes to Solid::NearestFace and is held; one outside goes
// ("outside") to the face it is most outside of, held if on its surface,
// or ("on_surface") to Solid::NearestFace.
FaceAssignment AssignFromPath(const Solid& solid,
                              const Eigen::Ref<const Path>& path,
                              Feasibility feasibility);

// Re-assignment after a solve at `path` with Ipopt multipliers `lambda` (one
// per row of `rows`, Ipopt's sign convention L = E + lambda^T g). Returns the
// number of waypoints changed (0: the assignment is stable, the path is a KKT
// point of the disjunctive problem).
int UpdateAssignment(const Solid& solid, Feasibility feasibility,
                     const Eigen::Ref<const Path>& path,
                     const std::vector<ConstraintRow>& rows,
                     const std::vector<double>& lambda,
                     FaceAssignment* assignment);

// A combinatorial improvement step for a stable assignment. Given its two
// neighbours, waypoint i's own energy is 2 |P_i - mid_i|^2 + const with mid_i
// their midpoint, so its best feasible position on its own is the feasible
// point nearest mid_i. For each waypoint next to a change of face, if that
// point lies on another face (or, "outside", is free) and is nearer mid_i,
// the waypoint moves there and takes that face (Gauss-Seidel, so each move
// lowers E). This lets waypoints cross edges, which the multiplier tests
// cannot do when no waypoint sits on the edge. Returns the number of moves.
int ImproveAcrossEdges(const Solid& solid, Feasibility feasibility, Path* path,
                       FaceAssignment* assignment);

// Coarse-to-fine: the coarse path resampled to n_fine waypoints (uniform in
// index), each new waypoint projected onto the face its coarse neighbours
// share; fills the fine assignment.
Path RefinePath(const Solid& solid, Feasibility feasibility,
                const Eigen::Ref<const Path>& coarse,
                const FaceAssignment& coarse_faces, int n_fine,
                FaceAssignment* fine_faces);

// Final clean-up of Ipopt's constraint tolerance: "outside" waypoints inside
// the solid and every "on_surface" waypoint are projected onto their face.
// Returns the largest move.
double PolishPath(const Solid& solid, Feasibility feasibility,
                  const FaceAssignment& assignment, Path* path);

}  // namespace bladepath::ipopt
