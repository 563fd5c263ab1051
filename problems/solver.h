#pragma once

#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "problems/metrics.h"
#include "problems/problem.h"

namespace bladepath {

enum class SolveStatus {
  kConverged,
  kAcceptable,
  kIterationLimit,
  kTimeLimit,
  kInfeasible,
  kNumericalError,
};
const char* StatusName(SolveStatus s);
// Throws InputError("status", ...) on an unknown name.
SolveStatus StatusFromName(const std::string& name);
inline bool IsSuccess(SolveStatus s) {
  return s == SolveStatus::kConverged || s == SolveStatus::kAcceptable;
}

// A solver's own setting, "nn_sa.schedule" is key "schedule" of solver nn_sa.
struct OptionSpec {
  enum class Type { kBool, kInt, kDouble, kString };
  std::string key;
  Type type = Type::kString;
  nlohmann::json default_value;      // null: "not set" (solver decides)
  std::vector<std::string> choices;  // for strings; empty = any
  std::string doc;
};

// Settings common to every solver. Sentinels mean "solver default".
struct CommonOptions {
  int max_iterations = -1;
  double max_time_s = std::numeric_limits<double>::infinity();
  double tolerance = -1.0;
};

struct SolveRequest {
  CommonOptions common;
  // This solver's typed options (keys without the solver prefix), complete
  // with defaults; produced by Solver::ResolveOptions.
  nlohmann::json options = nlohmann::json::object();
  std::optional<Path> initial_path;  // --init; N x 3 incl. start and goal
};

struct SolveResult {
  SolveStatus status = SolveStatus::kNumericalError;  // "not run"
  Path waypoints;
  int iterations = -1;
  double wall_time_ms = std::numeric_limits<double>::quiet_NaN();
  Metrics metrics;  // filled by Solver::Solve from waypoints, never by DoSolve
  // A proven lower bound on the problem's global optimum, filled by
  // Solver::Solve from the waypoints (certify/result_bound.h), and how.
  double lower_bound = std::numeric_limits<double>::quiet_NaN();
  std::string lower_bound_method;
  nlohmann::json options = nlohmann::json::object();  // effective options
  nlohmann::json details = nlohmann::json::object();  // solver-specific
};

// What a solver handles, after Drake's AreProgramAttributesSatisfied:
// Solver::Solve refuses any other problem before solving.
struct Capabilities {
  std::vector<Feasibility> feasibility = {Feasibility::kOutside,
                                          Feasibility::kOnSurface};
  // Whether it imposes a problem's `robot` block (its constraint sets).
  bool robot = true;
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  virtual std::vector<OptionSpec> option_specs() const = 0;
  virtual Capabilities capabilities() const { return {}; }

  // Types raw strings ("true", "1e-3", ...) against option_specs and fills
  // defaults. Throws InputError naming "<solver>.<key>" on a fault.
  virtual nlohmann::json ResolveOptions(
      const std::map<std::string, std::string>& raw) const;

  // Throws InputError naming the problem's field (e.g. "feasibility") when
  // the problem is outside capabilities().
  void CheckCapabilities(const Problem& problem) const;

  // Checks capabilities, times DoSolve, catches everything it throws
  // (numerical_error), checks the waypoints for NaN and computes the shared
  // metrics. The metrics set the final status: a path that breaks a
  // constraint by more than kFeasibilityTolerance is infeasible whatever
  // DoSolve said, and DoSolve's own status stays in details.solver_status.
  // On a problem with a robot, a path that breaks its limits
  // (RobotViolation) is infeasible in the same way.
  SolveResult Solve(const Problem& problem, const SolveRequest& request) const;

 protected:
  // For solvers that wrap another (solvers/search/global_strategy.h): its
  // DoSolve without the shared judging, which the wrapper's Solve does.
  static SolveResult InnerSolve(const Solver& inner, const Problem& problem,
                                const SolveRequest& request) {
    return inner.DoSolve(problem, request);
  }

 private:
  virtual SolveResult DoSolve(const Problem& problem,
                              const SolveRequest& request) const = 0;
};

// The effective options of a run as flat --set keys: common keys (null =
// solver default) and "<solver>.<key>" for the solver's own.
nlohmann::json EffectiveOptions(const std::string& solver,
                                const SolveRequest& request);

// Parses a raw string as the spec's type; throws InputError(field).
nlohmann::json ParseOptionValue(const OptionSpec& spec, const std::string& raw,
                                const std::string& field);

}  // namespace bladepath
