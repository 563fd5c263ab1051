// The tiny backend (docs/tiny.md): the local solve of tiny_local.h from the
// projected start (or the straight line, or --init), then the shared search
// phase over it. Outside mode only; small N (the least squares is dense).

#include <algorithm>
#include <any>
#include <string>
#include <vector>

#include "solvers/registry.h"
#include "solvers/search/moves.h"
#include "solvers/search/options.h"
#include "solvers/search/starts.h"
#include "solvers/search/strategy.h"
#include "solvers/tiny/tiny_local.h"

namespace bladepath {
namespace tiny {
namespace {

using nlohmann::json;

std::vector<OptionSpec> TinyOptionSpecs() {
  using T = OptionSpec::Type;
  std::vector<OptionSpec> specs = {
      {"run_iterations",
       T::kInt,
       50,
       {},
       "TinySolver iterations per run; a run that hits it restarts from "
       "the tangent planes where it stopped"},
      {"max_rounds",
       T::kInt,
       20,
       {},
       "active-set rounds of one local solve (hold waypoints that end "
       "inside, release those pulled off their face)"},
      {"max_waypoints",
       T::kInt,
       200,
       {},
       "largest N accepted: every iteration forms and factors a dense "
       "normal matrix of 2 to 3 (N - 2) unknowns"},
  };
  // The shared search's options, but for the settled-result cache, the
  // surface-grid start and the first stages (search::Solve's), which this
  // backend does not have.
  for (OptionSpec& spec : search::SharedSearchOptionSpecs()) {
    if (spec.key == "search.reuse_settled" ||
        spec.key == "search.surface_path" || spec.key == "search.first_stage") {
      continue;
    }
    specs.push_back(std::move(spec));
  }
  return specs;
}

int IntAtLeast(const json& o, const std::string& key, int min) {
  const int v = o.at(key).get<int>();
  if (v < min) {
    throw InputError("tiny." + key, "must be at least " + std::to_string(min));
  }
  return v;
}

SolveResult SolveTiny(const Problem& problem, const SolveRequest& request) {
  const json& o = request.options;
  LocalSettings s;
  s.run_iterations = IntAtLeast(o, "run_iterations", 1);
  s.max_rounds = IntAtLeast(o, "max_rounds", 1);
  const int max_waypoints = IntAtLeast(o, "max_waypoints", 3);
  s.shift_boundaries = !search::LocalSolverAlone(o);
  const int n = problem.num_waypoints;
  if (n > max_waypoints) {
    throw InputError("waypoints", "tiny solves at most tiny.max_waypoints = " +
                                      std::to_string(max_waypoints) +
                                      " waypoints densely, got " +
                                      std::to_string(n));
  }
  std::string init = search::LocalSolverAlone(o) ? "straight" : "projected";
  Path start;
  if (request.initial_path) {
    const Path& given = *request.initial_path;
    if (given.rows() != n || !given.allFinite()) {
      throw InputError("init", "expected " + std::to_string(n) +
                                   " finite waypoints, got " +
                                   std::to_string(given.rows()));
    }
    init = "warm_start";
    start = given;
  } else if (init == "straight") {
    start = StraightLinePath(problem);
  } else {
    start = search::ProjectedStart(problem, n);
  }
  search::Budget budget(request.common);
  SearchLocal local(problem, s, &budget);
  const search::LocalResult first =
      local.Resolve(start, search::Effort::kTrial);
  search::SearchPhaseSettings phase = search::ReadSearchPhaseSettings(o);
  phase.way_round_given = search::WayRoundGiven(init);
  const search::SearchPhaseResult searched =
      search::RunSearchPhase(problem, local, phase, budget, first);
  SolveResult result;
  json& details = result.details;
  details["init"] = init;
  search::WriteSearchDetails(searched, &details);
  search::ApplyPhaseBound(searched, &result);
  const LocalRun& best = std::any_cast<const LocalRun&>(
      (searched.ran ? searched.best : first).state);
  int held = 0;
  for (int i = 1; i + 1 < n; ++i) held += best.faces[i].held ? 1 : 0;
  details["settled"] = best.settled;
  details["rounds"] = best.rounds;
  details["runs"] = best.runs;
  details["boundary_shifts"] = best.shifts;
  details["held_waypoints"] = held;
  details["termination"] = best.termination;
  result.waypoints = best.path;
  // A face that answered NaN or inf anywhere in the solve: the search may
  // have settled round it, not at the optimum.
  result.status =
      local.non_finite() ? SolveStatus::kNumericalError : best.status;
  details["non_finite_face"] = local.non_finite();
  result.iterations = budget.used();
  result.options = o;
  return result;
}

}  // namespace
}  // namespace tiny

std::unique_ptr<Solver> MakeTinySolver() {
  Capabilities outside_only;
  outside_only.feasibility = {Feasibility::kOutside};
  return MakeFunctionSolver("tiny", tiny::TinyOptionSpecs, tiny::SolveTiny,
                            outside_only);
}

}  // namespace bladepath
