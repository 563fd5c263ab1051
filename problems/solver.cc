#include "problems/solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>

#include "problems/certify/result_bound.h"

namespace bladepath {

namespace {
constexpr const char* kStatusNames[] = {"converged",       "acceptable",
                                        "iteration_limit", "time_limit",
                                        "infeasible",      "numerical_error"};
}

const char* StatusName(SolveStatus s) {
  return kStatusNames[static_cast<int>(s)];
}

SolveStatus StatusFromName(const std::string& name) {
  for (int i = 0; i < 6; ++i) {
    if (name == kStatusNames[i]) return static_cast<SolveStatus>(i);
  }
  throw InputError("status", "unknown status '" + name + "'");
}

nlohmann::json ParseOptionValue(const OptionSpec& spec, const std::string& raw,
                                const std::string& field) {
  switch (spec.type) {
    case OptionSpec::Type::kBool:
      if (raw == "true" || raw == "1" || raw == "yes") return true;
      if (raw == "false" || raw == "0" || raw == "no") return false;
      throw InputError(field, "expected true or false, got '" + raw + "'");
    case OptionSpec::Type::kInt: {
      char* end = nullptr;
      errno = 0;
      const long long v = std::strtoll(raw.c_str(), &end, 10);
      if (raw.empty() || *end != '\0' || errno != 0 || v < -2147483647LL ||
          v > 2147483647LL) {
        throw InputError(field, "expected an integer, got '" + raw + "'");
      }
      return static_cast<int>(v);
    }
    case OptionSpec::Type::kDouble: {
      char* end = nullptr;
      const double v = std::strtod(raw.c_str(), &end);
      if (raw.empty() || *end != '\0' || !std::isfinite(v)) {
        throw InputError(field, "expected a finite number, got '" + raw + "'");
      }
      return v;
    }
    case OptionSpec::Type::kString:
      if (!spec.choices.empty()) {
        std::string list;
        for (const auto& c : spec.choices) {
          if (c == raw) return raw;
          list += (list.empty() ? "" : ", ") + c;
        }
        throw InputError(field, "unknown value '" + raw +
                                    "' (expected one of: " + list + ")");
      }
      return raw;
  }
  return raw;
}

nlohmann::json Solver::ResolveOptions(
    const std::map<std::string, std::string>& raw) const {
  const std::vector<OptionSpec> specs = option_specs();
  nlohmann::json resolved = nlohmann::json::object();
  for (const OptionSpec& spec : specs) resolved[spec.key] = spec.default_value;
  for (const auto& [key, value] : raw) {
    // A shared search option is spelled without the solver's name.
    const std::string field =
        key.rfind("search.", 0) == 0 ? key : name() + "." + key;
    const OptionSpec* match = nullptr;
    for (const OptionSpec& spec : specs) {
      if (spec.key == key) match = &spec;
    }
    if (match == nullptr) {
      std::string known;
      for (const OptionSpec& spec : specs) {
        known += (known.empty() ? "" : ", ") + spec.key;
      }
      throw InputError(field, "unknown option (known: " +
                                  (known.empty() ? "none" : known) + ")");
    }
    resolved[key] = ParseOptionValue(*match, value, field);
  }
  return resolved;
}

nlohmann::json EffectiveOptions(const std::string& solver,
                                const SolveRequest& request) {
  nlohmann::json j = nlohmann::json::object();
  const CommonOptions& c = request.common;
  j["max_iterations"] = c.max_iterations >= 0 ? nlohmann::json(c.max_iterations)
                                              : nlohmann::json();
  j["max_time_s"] = std::isfinite(c.max_time_s) ? nlohmann::json(c.max_time_s)
                                                : nlohmann::json();
  j["tolerance"] =
      c.tolerance > 0 ? nlohmann::json(c.tolerance) : nlohmann::json();
  for (auto it = request.options.begin(); it != request.options.end(); ++it) {
    j[solver + "." + it.key()] = it.value();
  }
  return j;
}

void Solver::CheckCapabilities(const Problem& problem) const {
  const std::vector<Feasibility> handled = capabilities().feasibility;
  if (std::find(handled.begin(), handled.end(), problem.feasibility) ==
      handled.end()) {
    throw InputError("feasibility", name() + " does not handle " +
                                        FeasibilityName(problem.feasibility));
  }
  if (problem.robot && !capabilities().robot) {
    throw InputError("robot", name() + " does not impose a robot's limits");
  }
}

SolveResult Solver::Solve(const Problem& problem,
                          const SolveRequest& request) const {
  CheckCapabilities(problem);
  const auto t0 = std::chrono::steady_clock::now();
  SolveResult result;
  try {
    result = DoSolve(problem, request);
  } catch (const InputError&) {
    throw;  // bad options are the caller's fault, not a solver fault
  } catch (const std::exception& e) {
    result = SolveResult();
    result.status = SolveStatus::kNumericalError;
    result.details["error"] = e.what();
  } catch (...) {
    result = SolveResult();
    result.status = SolveStatus::kNumericalError;
    result.details["error"] = "unknown exception";
  }
  const auto t1 = std::chrono::steady_clock::now();
  result.wall_time_ms =
      std::chrono::duration<double, std::milli>(t1 - t0).count();
  if (result.waypoints.rows() != problem.num_waypoints) {
    // No usable path: report the initial one so every field stays defined.
    result.details["error_path"] =
        "solver returned no path; straight line shown";
    result.waypoints = request.initial_path ? *request.initial_path
                                            : StraightLinePath(problem);
    if (IsSuccess(result.status)) result.status = SolveStatus::kNumericalError;
  }
  if (!result.waypoints.allFinite()) {
    result.status = SolveStatus::kNumericalError;
    result.details["error"] = "non-finite waypoint";
  }
  result.metrics = ComputeMetrics(*problem.solid, result.waypoints);
  if (problem.robot) {
    // Whatever a solver imposed (constraint sets), the metrics judge here.
    result.metrics.robot =
        ComputeRobotMetrics(*problem.solid, *problem.robot, result.waypoints);
  }
  // numerical_error stays: its path may be the placeholder above.
  const std::string violation = ConstraintViolation(problem, result.metrics);
  if (!violation.empty() && result.status != SolveStatus::kNumericalError &&
      result.status != SolveStatus::kInfeasible) {
    result.details["solver_status"] = StatusName(result.status);
    result.status = SolveStatus::kInfeasible;
  }
  if (!violation.empty()) result.details["constraint_violation"] = violation;
  // After the clock: the bound judges the result, it is not the solve's.
  // A bound the shared search proved (its proof search or the global
  // strategy) stands where it is stronger, and where it already meets the
  // path's energy to 1e-9 it is not proven again.
  const double energy = PathEnergy(result.waypoints);
  const bool proven =
      result.lower_bound >= energy * (1.0 - certify::kSettledGap);
  const certify::ResultBound bound =
      proven ? certify::ResultBound{}
             : certify::BoundFromPath(problem, result.waypoints);
  if (!proven && !(result.lower_bound >= bound.lower_bound)) {
    result.lower_bound = bound.lower_bound;
    result.lower_bound_method = bound.method;
    result.details["lower_bound"] = {{"method", bound.method},
                                     {"nodes", bound.nodes}};
    if (!bound.reason.empty()) {
      result.details["lower_bound"]["reason"] = bound.reason;
    }
  }
  result.options = EffectiveOptions(name(), request);
  return result;
}

}  // namespace bladepath
