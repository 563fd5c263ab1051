#include "solvers/search/solve.h"

#include <string>
#include <utility>

#include "solvers/search/options.h"
#include "solvers/search/starts.h"
#include "solvers/search/strategy.h"
#include "solvers/search/surface_path.h"

namespace bladepath::search {
namespace {

// A backend's own `init` option set to straight, or the local solver alone.
bool StraightStart(const nlohmann::json& options) {
  return LocalSolverAlone(options) ||
         (options.contains("init") && options.at("init") == "straight");
}

}  // namespace

SolveResult Solve(const Problem& problem, const SolveRequest& request,
                  Backend& backend, const BackendDefaults& defaults,
                  const Budget& budget) {
  const nlohmann::json& options = request.options;
  const int n = problem.num_waypoints;
  const FirstStage stage = ReadFirstStage(options, defaults.first_stage);
  SurfacePath surface_path;
  FirstStageResult first;
  if (request.initial_path) {
    first = RunLevels(backend, WarmStart(problem, *request.initial_path), {n},
                      "warm_start");
  } else if (StraightStart(options)) {
    first = RunLevels(backend, StraightLinePath(problem), {n}, "straight");
  } else if (SearchOptionOn(options, "search.surface_path") &&
             (surface_path =
                  ShortestSurfacePath(problem, {backend.SurfacePathCount(n)}))
                 .run) {
    // On a lofted blade the surface grid's shortest path stands in for the
    // first stage: it lies in the shortest geodesic's basin, which a
    // projected chord or a push-out need not.
    const int at = static_cast<int>(surface_path.path.rows());
    const std::vector<int> counts =
        at < n ? std::vector<int>{at, n} : std::vector<int>{n};
    first = RunLevels(backend, surface_path.path, counts, "surface_path");
  } else {
    first = RunFirstStage(problem, backend, stage, defaults.directions, budget);
  }
  // Two discrete choices the local solve cannot make (docs/cut_search.md):
  // how many waypoints lie on each side of a jump through the solid or a
  // change of face, and which basin the path is in.
  SearchPhaseSettings phase = ReadSearchPhaseSettings(options);
  phase.way_round_given = WayRoundGiven(first.init);
  phase.way_round_settled = first.way_round_settled;
  phase.projected_challenger = first.projected_challenger;
  first.incumbent.settled = first.incumbent.settled && !first.stop;
  SearchPhaseResult searched =
      RunSearchPhase(problem, backend, phase, budget, first.incumbent);
  SolveResult result;
  nlohmann::json& details = result.details;
  details["init"] = first.init;
  if (!first.multistart.is_null()) details["multistart"] = first.multistart;
  if (surface_path.run) {
    details["surface_path"] = SurfacePathDetails(surface_path);
  }
  WriteSearchDetails(searched, &details);
  ApplyPhaseBound(searched, &result);
  backend.Finish(
      searched.ran ? std::move(searched.best) : std::move(first.incumbent),
      &result);
  return result;
}

}  // namespace bladepath::search
