#pragma once

// Pieces of the Ceres backend exposed for tests; not part of the public API
// (this header needs the Ceres headers).

#include <ceres/types.h>

#include <string>
#include <vector>

#include "problems/problem.h"
#include "problems/solver.h"

namespace bladepath::ceres_backend {

// How far a waypoint is from feasible if it is held by face m, per face:
// outside: max(0, phi_m); on the surface: max(|phi_m|, max_{b != m} -phi_b).
std::vector<double> FaceViolations(const Solid& solid, const Vec3& p,
                                   Feasibility feasibility);

// Face a waypoint is held on (argmin of FaceViolations). Outside: argmin_m
// phi_m (the nearest exit if inside, the most clearly satisfied face if
// outside). On the surface: the face whose equality plus the other faces'
// hinges leave the least residual.
int AssignFace(const Solid& solid, const Vec3& p, Feasibility feasibility);

// Cheap feasibility violation of one waypoint (min of FaceViolations): depth
// inside (outside mode) or gap from the boundary (on_surface mode), to first
// order in the distance.
double ViolationProxy(const Solid& solid, const Vec3& p,
                      Feasibility feasibility);

// "auto" picks dense normal Cholesky up to dense_max_waypoints, SuiteSparse
// normal Cholesky above; otherwise the named solver. Throws InputError on an
// unknown name.
ceres::LinearSolverType ChooseLinearSolver(const std::string& option,
                                           int num_waypoints,
                                           int dense_max_waypoints);

// One Ceres run's termination as a bladepath status. NO_CONVERGENCE is a time
// limit if the time budget is spent, an iteration limit otherwise.
SolveStatus MapTermination(ceres::TerminationType type, bool time_exhausted);

}  // namespace bladepath::ceres_backend
