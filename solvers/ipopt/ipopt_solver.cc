// The ipopt backend's solve: its start, coarse-to-fine levels and the shared
// search phase over its local solve (docs/ipopt.md).

#include "solvers/ipopt/ipopt_solver.h"

#include <any>
#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "problems/metrics.h"
#include "solvers/ipopt/ipopt_local.h"
#include "solvers/ipopt/search_local.h"
#include "solvers/registry.h"
#include "solvers/search/options.h"
#include "solvers/search/starts.h"
#include "solvers/search/strategy.h"
#include "solvers/search/surface_path.h"

namespace bladepath {

SolveResult IpoptSolver::DoSolve(const Problem& problem,
                                 const SolveRequest& request) const {
  using ipopt::Clock;
  const Clock::time_point t0 = Clock::now();
  const Solid& solid = *problem.solid;
  const Feasibility feasibility = problem.feasibility;

  // Own settings, then the Ipopt pass-through (every key not our own).
  nlohmann::json options = request.options;
  if (options.empty() || !options.contains("init")) {
    options = ResolveOptions({});
    options.update(request.options);
  }
  ipopt::SolveSettings s;
  // The local solver alone (search.strategy none): the straight start at N
  // (no coarse levels), no searches or detours.
  const bool alone = search::LocalSolverAlone(options);
  s.init = alone ? "straight" : options.at("init").get<std::string>();
  s.coarse_waypoints = options.at("coarse_waypoints").get<int>();
  s.refine_ratio = options.at("refine_ratio").get<int>();
  s.max_rounds = options.at("max_rounds").get<int>();
  s.polish = options.at("polish").get<bool>();
  s.shared = search::ReadSharedOptions(options);
  for (auto it = options.begin(); it != options.end(); ++it) {
    if (!ipopt::IsOwnKey(it.key())) s.ipopt[it.key()] = it.value();
  }
  s.tol = request.common.tolerance > 0 ? request.common.tolerance
                                       : ipopt::DefaultTol(problem);
  search::Budget budget(request.common, t0);

  // The start and the waypoint counts to solve at.
  const int n = problem.num_waypoints;
  std::vector<int> levels = {n};
  Path path;
  std::string init;
  // On a lofted blade the surface grid's shortest path stands in for the
  // projected start and its coarse levels: it is at N and in the shortest
  // geodesic's basin, which a projected chord need not be.
  search::SurfacePath surface_path;
  if (request.initial_path) {
    path = *request.initial_path;
    init = "warm_start";
  } else if (s.init == "straight") {
    path = StraightLinePath(problem);
    init = "straight";
  } else if (s.shared.surface_path &&
             (surface_path = search::ShortestSurfacePath(problem)).run) {
    path = std::move(surface_path.path);
    init = "surface_path";
  } else {
    levels = ipopt::Levels(n, s.coarse_waypoints, s.refine_ratio);
    path = search::ProjectedStart(problem, levels.front());
    init = "surface";
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = ipopt::MakeApplication(s);

  // First level. Other basins (a path that jumps through the solid, the
  // other way round) are the shared search phase's to try.
  nlohmann::json level_log = nlohmann::json::array();
  ipopt::FaceAssignment faces = ipopt::AssignFromPath(solid, path, feasibility);
  ipopt::LevelOutcome outcome =
      ipopt::SolveLevel(*app, problem, s, &budget, &path, &faces);
  int total_rounds = outcome.rounds;
  nlohmann::json first_start;
  {
    Path polished = path;
    ipopt::PolishPath(solid, feasibility, faces, &polished);
    first_start = {{"energy", PathEnergy(polished)},
                   {"rounds", outcome.rounds},
                   {"iterations", outcome.iterations},
                   {"status", StatusName(outcome.status)}};
  }
  level_log.push_back(ipopt::LevelLog(levels.front(), outcome));
  SolveStatus status = outcome.status;
  bool stop = outcome.stop;
  ipopt::RunOutcome last = outcome.last;
  bool stable = outcome.stable;
  for (size_t level = 1; level < levels.size() && !stop; ++level) {
    ipopt::FaceAssignment fine;
    path = ipopt::RefinePath(solid, feasibility, path, faces, levels[level],
                             &fine);
    faces = std::move(fine);
    outcome = ipopt::SolveLevel(*app, problem, s, &budget, &path, &faces);
    total_rounds += outcome.rounds;
    level_log.push_back(ipopt::LevelLog(levels[level], outcome));
    status = outcome.status;
    stop = outcome.stop;
    last = outcome.last;
    stable = outcome.stable;
  }
  // Two discrete choices the smooth NLP cannot make (docs/cut_search.md):
  // how many waypoints lie on each side of a jump through the solid or a
  // change of face, and which basin the path is in: the shared search
  // phase over this backend's local solve.
  search::SearchPhaseSettings phase = search::ReadSearchPhaseSettings(options);
  phase.way_round_given = search::WayRoundGiven(init);
  ipopt::SearchLocal local(*app, problem, s, &budget, &total_rounds);
  search::LocalResult incumbent =
      local.Incumbent(path, faces, status, last, stable);
  incumbent.settled = !stop && IsSuccess(status);
  search::SearchPhaseResult searched = search::RunSearchPhase(
      problem, local, phase, budget, std::move(incumbent));
  if (searched.ran) {
    const ipopt::SearchState& state =
        std::any_cast<const ipopt::SearchState&>(searched.best.state);
    path = std::move(searched.best.path);
    faces = state.faces;
    status = state.status;
    last = state.last;
    stable = state.stable;
  }
  // A run cut short at a coarse level still returns N waypoints.
  if (path.rows() != n) {
    ipopt::FaceAssignment fine;
    path = ipopt::RefinePath(solid, feasibility, path, faces, n, &fine);
    faces = std::move(fine);
  }
  double polish_move = 0.0;
  if (s.polish) {
    polish_move = ipopt::PolishPath(solid, feasibility, faces, &path);
  }

  nlohmann::json per_face = nlohmann::json::object();
  for (int m = 0; m < solid.num_faces(); ++m)
    per_face[solid.face(m).name()] = 0;
  for (int i = 1; i + 1 < n; ++i) {
    per_face[solid.face(faces[i].face).name()] =
        per_face[solid.face(faces[i].face).name()].get<int>() + 1;
  }
  SolveResult result;
  result.status = status;
  result.waypoints = std::move(path);
  result.iterations = budget.used();
  result.details = {
      {"ipopt_status", ipopt::ReturnCodeName(last.code)},

      {"iterations", budget.used()},
      {"kkt_error", last.kkt_error},
      {"constraint_violation", last.constraint_violation},
      {"dual_infeasibility", last.dual_infeasibility},
      {"complementarity", last.complementarity},
      {"assignment_rounds", total_rounds},
      {"assignment_stable", stable},
      {"levels", level_log},
      {"first_start", first_start},
      {"init", init},
      {"tol",
       s.ipopt.contains("tol") ? s.ipopt.at("tol").get<double>() : s.tol},
      {"polish_max_move", polish_move},
      {"waypoints_per_face", per_face},
      {"time_ms",
       std::chrono::duration<double, std::milli>(Clock::now() - t0).count()},
  };
  search::WriteSearchDetails(searched, &result.details);
  search::ApplyPhaseBound(searched, &result);
  if (surface_path.run) {
    result.details["surface_path"] = search::SurfacePathDetails(surface_path);
  }
  if (last.code == Ipopt::Invalid_Option) {
    result.details["note"] =
        "Ipopt rejected an option at run time (e.g. a linear solver not "
        "built into this Ipopt)";
  }
  return result;
}

std::unique_ptr<Solver> MakeIpoptSolver() {
  return std::make_unique<IpoptSolver>();
}

}  // namespace bladepath
