// The tiny backend (docs/tiny.md): search::Solve over the local solve of
// tiny_local.h, from the projected start by default. Outside mode only;
// small N (the least squares is dense).

#include <string>
#include <vector>

#include "solvers/registry.h"
#include "solvers/search/moves.h"
#include "solvers/search/options.h"
#include "solvers/search/solve.h"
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
  // The shared search's options, but for the settled-result cache, which
  // this backend does not have.
  for (OptionSpec& spec : search::SharedSearchOptionSpecs()) {
    if (spec.key != "search.reuse_settled") specs.push_back(std::move(spec));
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
  search::Budget budget(request.common);
  SearchLocal backend(problem, s, &budget);
  SolveResult result = search::Solve(problem, request, backend,
                                     {search::FirstStage::kProjected}, budget);
  result.options = o;
  return result;
}

}  // namespace
}  // namespace tiny

std::unique_ptr<Solver> MakeTinySolver() {
  Capabilities outside_only;
  outside_only.feasibility = {Feasibility::kOutside};
  // Its least squares has no rows for a robot's constraint sets.
  outside_only.robot = false;
  return MakeFunctionSolver("tiny", tiny::TinyOptionSpecs, tiny::SolveTiny,
                            outside_only);
}

}  // namespace bladepath
