// The ceres backend: the path problem as nonlinear least squares with the
// feasibility constraint as a continued penalty (docs/ceres.md), its
// coarse multi-start and the shared searches over its refinement at N.

#include <algorithm>
#include <cmath>
#include <limits>

#include "solvers/ceres/local_solve.h"
#include "solvers/ceres/search_local.h"
#include "solvers/registry.h"
#include "solvers/search/moves.h"
#include "solvers/search/options.h"
#include "solvers/search/resample.h"
#include "solvers/search/starts.h"
#include "solvers/search/strategy.h"
#include "solvers/search/surface_path.h"
#include "solvers/search/way_round.h"

namespace bladepath {
namespace ceres_backend {
namespace {

using nlohmann::json;

// The multi-start level's settings: a looser tolerance and a smaller first
// trust region than at N.
Settings CoarseSettings(const Settings& s) {
  Settings coarse = s;
  coarse.function_tolerance = kCoarseFunctionTolerance;
  coarse.initial_radius *= kCoarseRadiusFactor;
  return coarse;
}

SolveResult SolveFeasibility(const Problem& problem,
                             const SolveRequest& request, const Settings& s,
                             Budget* budget) {
  SolveResult result;
  json& details = result.details;
  const int n = problem.num_waypoints;
  Path path;
  std::vector<Path> also_refine;  // a distinct near-tied finalist, at N
  // The multi-start chose a push-out, not the straight line or its
  // projection (PushOutPaths' first two): the chord's own basin at N is
  // still untried.
  bool chose_push_out = false;
  std::string init = s.init == "auto" ? "multistart" : s.init;
  if (request.initial_path) init = "warm_start";
  // On a lofted blade the surface grid's shortest path stands in for the
  // multi-start's candidates: it lies in the shortest geodesic's basin.
  const int nc = std::min(n, s.coarse_waypoints);
  search::SurfacePathSettings at_coarse;
  at_coarse.num_waypoints = nc;
  search::SurfacePath surface_path;
  if (init == "multistart" && s.shared.surface_path &&
      (surface_path = search::ShortestSurfacePath(problem, at_coarse)).run) {
    init = "surface_path";
    details["surface_path"] = search::SurfacePathDetails(surface_path);
  }
  // Only the searches re-solve, so only where they run is there anything
  // to reuse.
  SettledResults known_results(problem);
  SettledResults* const reuse =
      s.shared.reuse_settled && n <= search::CutSearchSettings{}.max_waypoints
          ? &known_results
          : nullptr;
  // The projected start first, where it already settles which way round
  // (search::WayRoundSettled at its own energy, a looser bound than the
  // optimum's): if its refinement still does, the multi-start has nothing
  // to choose; otherwise it competes with the finalists. (Only up to the
  // searches' waypoint limit: above it the search phase does not run, and
  // the certificate's checks along the path cost more than they save.)
  Refined projected;
  bool try_projected = false;
  Path start;  // the projected start at N
  if (init == "multistart" && !search::LocalSolverAlone(request.options) &&
      n <= search::CutSearchSettings{}.max_waypoints) {
    start = search::ProjectedStart(problem, n);
    try_projected = search::WayRoundSettled(problem, start, PathEnergy(start));
  }
  if (try_projected) {
    // Tightened at the multi-start's level first, as its finalists are: at
    // a large N a continuation from the projected line crawls.
    if (nc < n) {
      start = search::ProjectedStart(problem, nc);
      Continue(problem, &start, CoarseSettings(s),
               kCoarseTolFactor * problem.Size(), kCoarseStages, budget,
               s.initial_weight);
      start = search::ResampleByIndex(start, n);
    }
    projected = RefineAtN(problem, s, budget, start, true, reuse);
    if (Settled(projected) &&
        search::WayRoundSettled(problem, ProjectedPath(problem, projected.path),
                                projected.energy)) {
      init = "projected";
    }
  }
  details["init"] = init;
  if (init == "projected") {
    // Refined at N already: nothing to choose or refine below.
  } else if (init == "warm_start") {
    path = WarmStart(problem, *request.initial_path);
  } else if (init == "straight") {
    path = StraightLinePath(problem);
  } else if (init == "surface_path") {
    // Tightened at the multi-start's level first, as its finalists are: at
    // N a continuation from a grid path crawls along the surface.
    path = std::move(surface_path.path);
    if (nc < n) {
      Continue(problem, &path, CoarseSettings(s),
               kCoarseTolFactor * problem.Size(), kCoarseStages, budget,
               s.initial_weight);
      path = search::ResampleByIndex(path, n);
    }
  } else {
    // Coarse multi-start: each candidate tightened by a short continuation,
    // judged by the energy of its projection; the best is refined at N.
    std::vector<Path> candidates =
        search::PushOutPaths(problem, nc, s.directions);
    const double tol = kCoarseTolFactor * problem.Size();
    const Settings coarse = CoarseSettings(s);
    // Screening: a few iterations each; only the most promising finalists
    // are run to convergence (most candidates share a basin, and the ones
    // that wander over a cap or an edge are the slow ones).
    Settings screen = coarse;
    screen.run_iteration_cap = kScreenIterations;
    std::vector<double> screened(candidates.size(),
                                 std::numeric_limits<double>::infinity());
    for (size_t k = 0; k < candidates.size() && !budget->Exhausted(); ++k) {
      const Continuation c = Continue(problem, &candidates[k], screen, tol, 1,
                                      budget, s.initial_weight);
      if (c.status != SolveStatus::kNumericalError) {
        screened[k] = ProjectedEnergy(problem, candidates[k]);
      }
    }
    std::vector<int> order(candidates.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return screened[a] < screened[b]; });
    json energies = json::object();
    std::vector<std::pair<double, int>> finalists;  // coarse energy, index
    int chosen = -1;
    double best = std::numeric_limits<double>::infinity();
    // Finalists: the best screened candidates of distinct basins (equal
    // screened energies mean the same basin).
    std::vector<int> picked;
    for (const int k : order) {
      if (static_cast<int>(picked.size()) == kFinalists) break;
      if (!std::isfinite(screened[k])) break;
      if (!picked.empty() &&
          screened[k] <= screened[picked.back()] * (1.0 + kSameBasin)) {
        continue;
      }
      picked.push_back(k);
    }
    // A runner-up that runs into the first finalist's basin stops there.
    const Path* first = nullptr;
    json merged = json::array();
    for (const int k : picked) {
      if (budget->Exhausted()) break;
      const Continuation c = Continue(
          problem, &candidates[k], coarse, tol, kCoarseStages, budget,
          s.initial_weight, nullptr, s.merge_finalists ? first : nullptr);
      if (c.merged) {
        merged.push_back(k);
        continue;
      }
      const double e = c.status == SolveStatus::kNumericalError
                           ? std::numeric_limits<double>::infinity()
                           : ProjectedEnergy(problem, candidates[k]);
      energies[std::to_string(k)] = std::isfinite(e) ? json(e) : json(nullptr);
      if (std::isfinite(e)) finalists.emplace_back(e, k);
      if (e < best) {
        best = e;
        chosen = k;
      }
      if (first == nullptr && std::isfinite(e)) first = &candidates[k];
    }
    json screened_json = json::array();
    for (double e : screened) {
      screened_json.push_back(std::isfinite(e) ? json(e) : json(nullptr));
    }
    if (chosen < 0) chosen = order.empty() ? 0 : order[0];
    chose_push_out = chosen > 1;
    details["multistart"] = {
        {"coarse_waypoints", nc},     {"candidates", candidates.size()},
        {"chosen", chosen},           {"screened_energies", screened_json},
        {"merged_finalists", merged}, {"finalist_energies", energies}};
    path = nc == n ? candidates[chosen]
                   : search::ResampleByIndex(candidates[chosen], n);
    // A coarse path cuts corners (a cap's edge, a thin edge) that a fine one
    // cannot, so a second distinct finalist within kRefineMargin is refined
    // at N as well and the two are compared there.
    for (const auto& [e, k] : finalists) {
      if (k != chosen && e > best * (1.0 + kSameBasin) &&
          e <= best * (1.0 + kRefineMargin)) {
        also_refine.push_back(nc == n
                                  ? candidates[k]
                                  : search::ResampleByIndex(candidates[k], n));
      }
    }
  }
  const int coarse_iterations = budget->used();
  Refined best;
  json refined = json::array();
  if (init == "projected") {
    best = std::move(projected);
  } else {
    also_refine.insert(also_refine.begin(), path);
  }
  for (size_t k = 0; k < also_refine.size(); ++k) {
    if (k > 0 && budget->Exhausted()) break;
    Refined r = RefineAtN(problem, s, budget, also_refine[k],
                          also_refine.size() > 1, reuse);
    refined.push_back(std::isfinite(r.energy) ? json(r.energy) : json(nullptr));
    if (k == 0 || (r.c.status != SolveStatus::kNumericalError &&
                   (best.c.status == SolveStatus::kNumericalError ||
                    r.energy < best.energy))) {
      best = std::move(r);
    }
  }
  // The projected start, refined already, competes with the finalists.
  const bool projected_won = try_projected && init != "projected" &&
                             Settled(projected) &&
                             (best.c.status == SolveStatus::kNumericalError ||
                              projected.energy < best.energy);
  if (projected_won) best = std::move(projected);
  if (details.contains("multistart")) {
    details["multistart"]["refined_energies"] = refined;
    details["multistart"]["projected_won"] = projected_won;
  }
  // Two discrete choices the continuation cannot make (docs/cut_search.md):
  // how many waypoints lie on each side of a jump through the solid or a
  // change of face, and which basin the path is in: the shared search
  // phase over this backend's refinement at N, with the same settings as
  // every backend.
  search::SearchPhaseSettings phase =
      search::ReadSearchPhaseSettings(request.options);
  phase.way_round_given = search::WayRoundGiven(init);
  phase.way_round_settled = init == "projected";
  phase.projected_challenger = chose_push_out;
  SearchLocal local(problem, s, budget, reuse, known_results);
  const search::SearchPhaseResult searched = search::RunSearchPhase(
      problem, local, phase, *budget, SearchLocal::ToResult(best));
  search::WriteSearchDetails(searched, &details);
  search::ApplyPhaseBound(searched, &result);
  if (searched.ran) best = std::any_cast<const Refined&>(searched.best.state);
  path = best.path;
  Continuation& c = best.c;
  const int flips = best.flips;
  details["polish"] = {{"accepted", best.polish.accepted},
                       {"converged", best.polish.converged},
                       {"message", best.polish.message},
                       {"iterations", best.polish.iterations},
                       {"energy_before", best.polish.energy_before},
                       {"energy_after", best.polish.energy_after}};
  // The polish converging on the faces settles a continuation that only
  // ran out of its per-run iterations.
  if (c.status == SolveStatus::kIterationLimit && best.polish.accepted &&
      best.polish.converged && !budget->Exhausted()) {
    c.status = SolveStatus::kConverged;
  }
  int moved = 0;
  const double largest_move =
      s.project ? ProjectPath(problem, &path, &moved) : 0.0;
  double final_violation = 0.0;
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 p = path.row(i).transpose();
    final_violation =
        std::max(final_violation,
                 ViolationProxy(*problem.solid, p, problem.feasibility));
  }
  result.status = c.status;
  if (result.status == SolveStatus::kAcceptable &&
      final_violation > s.feasibility_tol) {
    result.status = SolveStatus::kInfeasible;
  }
  result.waypoints = path;
  result.iterations = budget->used();
  details["mode"] = FeasibilityName(problem.feasibility);
  details["penalty_stages"] = c.stages;
  details["final_weight"] = c.weight;
  details["linear_solver"] = c.linear_solver;
  details["reassignments"] = c.reassignments;
  details["boundary_shifts"] = flips;
  details["coarse_iterations"] = coarse_iterations;
  details["fine_iterations"] = budget->used() - coarse_iterations;
  details["violation_before_projection"] = c.violation;
  details["met_tolerance"] = c.met_tolerance;
  details["projected_waypoints"] = moved;
  details["largest_projection_move"] = largest_move;
  details["last_message"] = c.message;
  return result;
}

std::vector<OptionSpec> CeresOptionSpecs() {
  using T = OptionSpec::Type;
  std::vector<OptionSpec> specs = SharedCeresOptionSpecs(
      "auto: multistart; --init wins",
      "sideways push-out directions of the coarse multi-start");
  const std::vector<OptionSpec> own = {
      {"coarse_waypoints",
       T::kInt,
       17,
       {},
       "waypoints of the multi-start level"},
      {"initial_weight", T::kDouble, 1e4, {}, "first penalty weight w"},
      {"max_weight", T::kDouble, 1e14, {}, "largest penalty weight"},
      {"max_stages", T::kInt, 12, {}, "penalty stages at full N"},
      {"feasibility_tol",
       T::kDouble,
       1e-10,
       {},
       "violation (m) the penalty must reach before the final projection"},
      {"polish",
       T::kBool,
       true,
       {},
       "L-BFGS on the faces (Manifold) after the continuation"},
      {"project",
       T::kBool,
       true,
       {},
       "exact final projection onto the boundary"},
      {"merge_finalists",
       T::kBool,
       true,
       {},
       "the multi-start's runner-up stops once it is within 5 % of the "
       "part's size of the first finalist's path (docs/ceres.md)"},
      {"threads", T::kInt, 1, {}, "Ceres threads (1: deterministic)"},
  };
  specs.insert(specs.end(), own.begin(), own.end());
  for (OptionSpec& spec : search::SharedSearchOptionSpecs()) {
    specs.push_back(std::move(spec));
  }
  return specs;
}

SolveResult SolveCeres(const Problem& problem, const SolveRequest& request) {
  Settings s = ReadSettings(request, false);
  s.initial_radius = kInitialRadiusFactor * problem.Size();
  Budget budget(request.common);
  SolveResult result = SolveFeasibility(problem, request, s, &budget);
  result.options = request.options;
  return result;
}

}  // namespace
}  // namespace ceres_backend

std::unique_ptr<Solver> MakeCeresSolver() {
  return MakeFunctionSolver("ceres", ceres_backend::CeresOptionSpecs,
                            ceres_backend::SolveCeres);
}

}  // namespace bladepath
