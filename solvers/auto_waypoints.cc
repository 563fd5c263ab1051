#include "solvers/auto_waypoints.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "problems/metrics.h"
#include "problems/robot_metrics.h"

namespace bladepath {

namespace {

// The most a path of n segments within the reach metric's tolerance can
// cost: n (step_max (1 + kStepTolerance))^2.
double MaxEnergy(const Robot& robot, int n) {
  const double s = robot.step_max * (1.0 + kStepTolerance);
  return n * s * s;
}

std::string Format(const char* fmt, double a, double b, int n) {
  char buf[200];
  std::snprintf(buf, sizeof buf, fmt, n, a, b);
  return buf;
}

}  // namespace

int FirstSegmentCount(const Problem& problem) {
  const double d = (problem.goal - problem.start).norm();
  const double s = problem.robot->step_max * (1.0 + kStepTolerance);
  int n = std::max(2, static_cast<int>(std::ceil(d / s)));
  while (n > 2 && (n - 1) * s >= d) --n;  // ceil's rounding, either way
  while (n * s < d) ++n;
  return n;
}

SolveResult SolveAutoWaypoints(const Solver& solver, Problem* problem,
                               const SolveRequest& request) {
  if (!problem->robot) throw InputError("waypoints", "\"auto\" needs a robot");
  const Robot& robot = *problem->robot;
  const int first = FirstSegmentCount(*problem);
  const int last = kAutoSegmentFactor * first + kAutoExtraSegments;
  const double d = (problem->goal - problem->start).norm();
  nlohmann::json tried = nlohmann::json::array();
  SolveRequest req = request;
  req.initial_path.reset();
  SolveResult result;
  int n = first;
  // Proven while every count below n is ruled out.
  bool proven = true;
  std::string reason =
      first == 2 ? "fewer than 2 segments leave no free footprint"
                 : Format(
                       "%d segments reach at most %.17g m < |goal - start| "
                       "%.17g m",
                       (first - 1) * robot.step_max * (1.0 + kStepTolerance), d,
                       first - 1);
  for (; n <= last; ++n) {
    problem->num_waypoints = n + 1;
    result = solver.Solve(*problem, req);
    nlohmann::json row = {{"segments", n},
                          {"status", StatusName(result.status)},
                          {"energy", result.metrics.energy},
                          {"max_energy", MaxEnergy(robot, n)}};
    row["lower_bound"] = std::isfinite(result.lower_bound)
                             ? nlohmann::json(result.lower_bound)
                             : nlohmann::json(nullptr);
    tried.push_back(row);
    if (IsSuccess(result.status)) break;
    const RobotMetrics* m =
        result.metrics.robot ? &*result.metrics.robot : nullptr;
    if (m != nullptr && (m->start_foot_margin < -kFeasibilityTolerance ||
                         m->goal_foot_margin < -kFeasibilityTolerance)) {
      // No count helps: the problem itself is infeasible.
      proven = false;
      reason = "no plan: " + RobotViolation(robot, *m);
      break;
    }
    if (proven) {
      if (result.lower_bound > MaxEnergy(robot, n)) {
        reason += "; " + Format(
                             "%d segments: energy >= %.17g > n step_max^2 "
                             "%.17g",
                             result.lower_bound, MaxEnergy(robot, n), n);
      } else {
        proven = false;
        reason = Format(
            "%d segments gave no plan, and their lower bound "
            "%.17g does not exceed n step_max^2 %.17g",
            result.lower_bound, MaxEnergy(robot, n), n);
      }
    }
  }
  const bool found = IsSuccess(result.status);
  if (!found) {
    n = std::min(n, last);
    proven = false;
    if (reason.rfind("no plan", 0) != 0) {
      reason = "no plan found with " + std::to_string(first) + " to " +
               std::to_string(last) + " segments";
    }
  }
  result.details["waypoints_auto"] = {
      {"waypoints", n + 1},
      {"segments", n},
      {"waypoints_minimal", proven ? "proven" : "not proven"},
      {"reason", reason},
      {"tried", tried}};
  return result;
}

SolveResult SolveDispatch(const Solver& solver, Problem* problem,
                          const SolveRequest& request) {
  if (problem->auto_waypoints) {
    return SolveAutoWaypoints(solver, problem, request);
  }
  return solver.Solve(*problem, request);
}

nlohmann::json WithAutoWaypoints(const SolveResult& result,
                                 nlohmann::json result_json) {
  if (!result.details.contains("waypoints_auto")) return result_json;
  const nlohmann::json& a = result.details["waypoints_auto"];
  result_json["waypoints_minimal"] = a["waypoints_minimal"];
  result_json["waypoints_minimal_reason"] = a["reason"];
  return result_json;
}

}  // namespace bladepath
