#pragma once

// `"waypoints": "auto"`: the fewest footsteps. A robot path of n segments,
// each at most step_max, has energy E <= n step_max^2 (and, conversely,
// max step^2 >= E / n), so n segments are ruled out by distance when
// n step_max < |goal - start|, and by a proven lower bound on the energy at
// n segments above n step_max^2 (the bound every result carries,
// certify/result_bound.h: a bound without the robot, which only adds
// constraints). SolveAutoWaypoints tries n = ceil(|goal - start| / step_max)
// segments and up, each a full Solver::Solve (the shared metrics judge it),
// and stops at the first success: at that N the solver minimised the energy.

#include <nlohmann/json.hpp>

#include "problems/solver.h"

namespace bladepath {

// The most segments tried beyond the first count, as a multiple of it.
inline constexpr int kAutoSegmentFactor = 2;
inline constexpr int kAutoExtraSegments = 8;

// The first segment count worth trying: the smallest n with
// n step_max (1 + kStepTolerance) >= |goal - start| (at least 2).
int FirstSegmentCount(const Problem& problem);

// Solves `problem` (auto_waypoints set, a robot given) at the fewest
// segments that give a plan; sets problem->num_waypoints to the N of the
// result returned (the first success, else the last count tried). The
// result's details.waypoints_auto holds "waypoints" (N), "segments",
// "waypoints_minimal" ("proven" | "not proven"), "reason" and per count
// tried its status and lower bound. request.initial_path is ignored (it
// has one N).
SolveResult SolveAutoWaypoints(const Solver& solver, Problem* problem,
                               const SolveRequest& request);

// Solver::Solve, or SolveAutoWaypoints where the problem asks for it; for
// the command line, which writes `waypoints_minimal` beside the result.
SolveResult SolveDispatch(const Solver& solver, Problem* problem,
                          const SolveRequest& request);

// `result_json` (ResultToJson of `result`) with, for an auto count,
// top-level "waypoints_minimal" and "waypoints_minimal_reason".
nlohmann::json WithAutoWaypoints(const SolveResult& result,
                                 nlohmann::json result_json);

}  // namespace bladepath
