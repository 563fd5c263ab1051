// The ipopt backend's solve: starts, coarse-to-fine levels, the crossing
// trials and the shared searches over its local solve (docs/ipopt.md).

#include "solvers/ipopt/ipopt_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "problems/metrics.h"
#include "solvers/cut_search.h"
#include "solvers/detour_start.h"
#include "solvers/discrete_start.h"
#include "solvers/ipopt/ipopt_local.h"
#include "solvers/registry.h"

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
  s.init = options.at("init").get<std::string>();
  s.coarse_waypoints = options.at("coarse_waypoints").get<int>();
  s.refine_ratio = options.at("refine_ratio").get<int>();
  s.max_rounds = options.at("max_rounds").get<int>();
  s.polish = options.at("polish").get<bool>();
  s.multi_start = options.at("multi_start").get<bool>();
  s.edge_search = options.at("edge_search").get<bool>();
  s.reuse_settled = options.at("reuse_settled").get<bool>();
  s.detour_start = options.at("detour_start").get<bool>();
  s.cut_search = options.at("cut_search").get<bool>();
  s.discrete_start = options.at("discrete_start").get<bool>();
  if (options.at("search.strategy").get<std::string>() == "none") {
    // The local solver alone: the straight start at N (no coarse levels),
    // no multi-start, crossing trials, searches or detours.
    s.init = "straight";
    s.multi_start = false;
    s.edge_search = false;
    s.reuse_settled = false;
    s.detour_start = false;
    s.cut_search = false;
    s.discrete_start = false;
  }
  for (auto it = options.begin(); it != options.end(); ++it) {
    if (!ipopt::IsOwnKey(it.key())) s.ipopt[it.key()] = it.value();
  }
  s.tol = request.common.tolerance > 0 ? request.common.tolerance
                                       : ipopt::DefaultTol(problem);
  search::Budget budget(request.common, t0);

  // Initial path(s) and the waypoint counts to solve at.
  const int n = problem.num_waypoints;
  std::vector<int> levels = {n};
  std::vector<Path> starts;
  std::string init;
  if (request.initial_path) {
    starts.push_back(*request.initial_path);
    init = "warm_start";
  } else if (s.init == "straight") {
    starts.push_back(StraightLinePath(problem));
    init = "straight";
  } else {
    levels = ipopt::Levels(n, s.coarse_waypoints, s.refine_ratio);
    starts.push_back(ipopt::SurfaceInitialPath(problem, levels.front()));
    init = "surface";
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = ipopt::MakeApplication(s);

  // First level: every start; the lowest polished energy wins.
  int total_rounds = 0;
  // The user's iteration or time budget is spent (checked between solves).
  const auto budget_spent = [&] { return budget.Exhausted(); };
  nlohmann::json level_log = nlohmann::json::array();
  nlohmann::json start_log = nlohmann::json::array();
  Path path;
  ipopt::FaceAssignment faces;
  ipopt::LevelOutcome outcome;
  double best_energy = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < starts.size(); ++k) {
    Path candidate = starts[k];
    ipopt::FaceAssignment candidate_faces =
        ipopt::AssignFromPath(solid, candidate, feasibility);
    const ipopt::LevelOutcome o = ipopt::SolveLevel(
        *app, problem, s, &budget, &candidate, &candidate_faces,
        k == 0 ? -1 : ipopt::kDetourStartCap);
    total_rounds += o.rounds;
    Path polished = candidate;
    ipopt::PolishPath(solid, feasibility, candidate_faces, &polished);
    const double energy = PathEnergy(polished);
    start_log.push_back({{"energy", energy},
                         {"rounds", o.rounds},
                         {"iterations", o.iterations},
                         {"status", StatusName(o.status)}});
    // A failed start only wins if nothing better exists.
    const bool better =
        k == 0 || (IsSuccess(o.status) &&
                   (!IsSuccess(outcome.status) || energy < best_energy));
    if (better) {
      best_energy = energy;
      path = std::move(candidate);
      faces = std::move(candidate_faces);
      outcome = o;
    }
    if (budget_spent()) break;
    // The projected start's solution still cuts deep through the solid: the
    // projection split it (start and goal nearly "antipodal"). Also try
    // going round each side.
    if (k == 0 && init == "surface" && s.multi_start && HasSplit(solid, path)) {
      for (Path& p : DetourPaths(problem, levels.front())) {
        starts.push_back(std::move(p));
      }
    }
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
  // Where the path changes face is a discrete choice the smooth NLP cannot
  // make: shift each change by one waypoint either way and keep a shift that
  // lowers the (polished) energy, until none does.
  nlohmann::json crossing_log = nlohmann::json::array();
  // Only for paths over three or more face runs: a short run on an
  // intermediate face (a trailing edge between suction and pressure) is
  // where the count matters; a single change is left to ImproveAcrossEdges
  // and the multiplier tests, which keeps the default parts cheap.
  // (A run stopped at a coarse level has fewer entries: nothing to search.)
  int changes_of_face = 0;
  for (size_t i = 1; i + 2 < faces.size(); ++i) {
    changes_of_face += faces[i].face != faces[i + 1].face;
  }
  if (!stop && IsSuccess(status) && s.edge_search && path.rows() == n &&
      changes_of_face >= 2) {
    Path polished = path;
    ipopt::PolishPath(solid, feasibility, faces, &polished);
    double energy = PathEnergy(polished);
    int trials = 0;
    bool improved = true;
    while (improved && trials < ipopt::kMaxCrossingTrials) {
      improved = false;
      for (int i = 1; i + 2 < n && !improved; ++i) {
        if (faces[i].face == faces[i + 1].face) continue;
        // Waypoint i takes its successor's face, or i+1 its predecessor's.
        for (const auto& [w, face] :
             {std::pair<int, int>{i, faces[i + 1].face},
              std::pair<int, int>{i + 1, faces[i].face}}) {
          if (trials >= ipopt::kMaxCrossingTrials) break;
          Path trial = path;
          ipopt::FaceAssignment trial_faces = faces;
          if (!ipopt::MoveToFace(solid, feasibility, w, face, &trial,
                                 &trial_faces)) {
            continue;
          }
          ++trials;
          const ipopt::LevelOutcome o =
              ipopt::SolveLevel(*app, problem, s, &budget, &trial, &trial_faces,
                                ipopt::kTrialCap);
          total_rounds += o.rounds;
          Path trial_polished = trial;
          ipopt::PolishPath(solid, feasibility, trial_faces, &trial_polished);
          const double e = PathEnergy(trial_polished);
          crossing_log.push_back({{"waypoint", w},
                                  {"face", solid.face(face).name()},
                                  {"energy", e},
                                  {"status", StatusName(o.status)}});
          if (IsSuccess(o.status) && e < energy * (1 - 1e-12)) {
            energy = e;
            path = std::move(trial);
            faces = std::move(trial_faces);
            last = o.last;
            stable = o.stable;
            improved = true;
            break;
          }
          if (budget_spent()) trials = ipopt::kMaxCrossingTrials;
        }
      }
    }
  }
  // Two discrete choices the smooth NLP cannot make (docs/cut_search.md):
  // how many waypoints lie on each side of a jump through the solid or a
  // change of face (the shared local search), and which basin the path is
  // in (the shared discrete program over boundary samples, re-solved from
  // if it finds another one).
  CutSearchResult cuts;
  DiscreteStart discrete;
  bool discrete_won = false;
  nlohmann::json resolved_energies = nlohmann::json::array();
  nlohmann::json detour_energies = nlohmann::json::array();
  bool detour_won = false;
  int settled_reuses = 0;
  if (!stop && IsSuccess(status) && path.rows() == n &&
      n <= CutSearchSettings{}.max_waypoints &&
      (s.cut_search || s.discrete_start || s.detour_start)) {
    ipopt::FaceAssignment trial_faces;
    ipopt::LevelOutcome trial_outcome;
    const auto polished = [&](Path p, const ipopt::FaceAssignment& f) {
      ipopt::PolishPath(solid, feasibility, f, &p);
      return p;
    };
    std::vector<Path> solved;  // every re-solve's optimum, for the challengers
    // The incumbent and every settled re-solve, for trials that lead back.
    ipopt::KnownResults known(problem);
    {
      ipopt::LevelOutcome incumbent;
      incumbent.status = status;
      incumbent.last = last;
      incumbent.stable = stable;
      known.Add(faces, path, {faces, path, incumbent});
    }
    // Re-solves in place from a trial path (at most `cap` iterations); the
    // polished energy, or +inf if the outer loop did not settle.
    const auto resolve_capped = [&](Path* trial, int cap) {
      trial_faces = ipopt::AssignFromPath(solid, *trial, feasibility);
      trial_outcome =
          ipopt::SolveLevel(*app, problem, s, &budget, trial, &trial_faces, cap,
                            s.reuse_settled ? &known : nullptr);
      total_rounds += trial_outcome.rounds;
      if (!IsSuccess(trial_outcome.status) || !trial_outcome.stable) {
        return std::numeric_limits<double>::infinity();
      }
      if (!trial_outcome.reused) {
        known.Add(trial_faces, *trial, {trial_faces, *trial, trial_outcome});
      }
      solved.push_back(polished(*trial, trial_faces));
      return PathEnergy(solved.back());
    };
    const auto resolve = [&](Path* trial) {
      return resolve_capped(trial, ipopt::kTrialCap);
    };
    // A path being improved, with the state of the solve that gave it.
    struct Branch {
      Path path;
      ipopt::FaceAssignment faces;
      ipopt::RunOutcome last;
      bool stable = false;
      double energy = 0.0;
    };
    const auto search = [&](Branch* b) {
      if (!s.cut_search) return;
      const auto accept = [&] {
        b->faces = trial_faces;
        b->last = trial_outcome.last;
        b->stable = trial_outcome.stable;
      };
      const CutSearchResult r =
          SearchCuts(problem, CutSearchSettings{}, b->energy, &b->path, resolve,
                     accept, budget_spent);
      b->energy = r.energy;
      cuts.trials += r.trials;
      cuts.accepted += r.accepted;
    };
    const Path solved_path = polished(path, faces);
    Branch best{path, faces, last, stable, PathEnergy(solved_path)};
    // The detours' trigger: a segment over 4x the mean that cuts the solid
    // (the cut search's depth ratio, where the shared split test asks 0.25).
    const auto splits = [&](const Path& polished_path) {
      return s.detour_start &&
             HasSplit(solid, polished_path, kSplitLengthRatio, kCutDepthRatio);
    };
    // A re-solve from another basin's start: a result within
    // kChallengerSearchMargin of `reference` gets the cut search too, and
    // replaces the best if lower. Returns the re-solve's energy (+inf if it
    // did not settle); `resolved` (optional) gets its polished path.
    const auto challenge = [&](Path start, double reference, int cap, bool* won,
                               Path* resolved) {
      Branch challenger;
      challenger.path = std::move(start);
      challenger.energy = resolve_capped(&challenger.path, cap);
      const double energy = challenger.energy;
      if (resolved != nullptr && std::isfinite(energy)) {
        *resolved = solved.back();
      }
      if (energy <= reference * (1.0 + kChallengerSearchMargin)) {
        challenger.faces = trial_faces;
        challenger.last = trial_outcome.last;
        challenger.stable = trial_outcome.stable;
        search(&challenger);
        if (challenger.energy < best.energy * (1.0 - 1e-12)) {
          best = std::move(challenger);
          *won = true;
        }
      }
      return std::isfinite(energy) ? nlohmann::json(energy)
                                   : nlohmann::json(nullptr);
    };
    // Checked on the solved path, before the cut search moves its jump.
    const bool split = splits(solved_path);
    search(&best);
    if (s.discrete_start && !budget_spent()) {
      const Path incumbent = polished(best.path, best.faces);
      const std::vector<DiscreteStart> found =
          DiscretePaths(problem, DiscreteStartSettings{}, best.energy);
      discrete = found.front();
      const double incumbent_energy = best.energy;
      for (const DiscreteStart& d : found) {
        if (budget_spent() || !IsChallenger(problem, d, incumbent, solved)) {
          continue;
        }
        resolved_energies.push_back(challenge(d.path, incumbent_energy,
                                              ipopt::kTrialCap, &discrete_won,
                                              nullptr));
      }
    }
    // The path jumps through the solid: going round on some side may be
    // cheaper, in a basin the first level did not reach (its own detours
    // run only where the projected start splits). From a detour the outer
    // loop can settle with its waypoints bunched on one face, a count the
    // NLP cannot change, so each detour's result is also re-solved evenly
    // spaced (docs/cut_search.md §3).
    // (Also checked after the searches: the cut search can move a jump to
    // where it splits the path, e.g. next to the goal.)
    if (split || splits(polished(best.path, best.faces))) {
      const double incumbent_energy = best.energy;
      for (Path& start : DetourPaths(problem, n)) {
        if (budget_spent()) break;
        Path resolved;
        detour_energies.push_back(challenge(std::move(start), incumbent_energy,
                                            ipopt::kDetourStartCap, &detour_won,
                                            &resolved));
        if (resolved.rows() != n || budget_spent()) continue;
        Path spaced = EvenlySpaced(problem, resolved);
        // Re-solved only if it lies in another basin than the detour's own.
        if (LargestWaypointDistance(spaced, resolved) <=
            kAnotherBasinDistance * problem.Size()) {
          continue;
        }
        detour_energies.push_back(challenge(std::move(spaced), incumbent_energy,
                                            ipopt::kTrialCap, &detour_won,
                                            nullptr));
      }
    }
    path = std::move(best.path);
    faces = std::move(best.faces);
    last = best.last;
    stable = best.stable;
    settled_reuses = known.reuses;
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
      {"starts", start_log.size()},
      {"crossing_trials", crossing_log},
      {"cut_search", {{"trials", cuts.trials}, {"accepted", cuts.accepted}}},
      {"settled_reuses", settled_reuses},
      {"discrete_start",
       {{"run", discrete.run},
        {"waypoints", discrete.waypoints},
        {"samples", discrete.samples},
        {"candidates", discrete.candidates},
        {"energy", discrete.run ? nlohmann::json(discrete.energy)
                                : nlohmann::json(nullptr)},
        {"resolved_energies", resolved_energies},
        {"won", discrete_won}}},
      {"detour_start", {{"energies", detour_energies}, {"won", detour_won}}},
      {"start_log", start_log},
      {"init", init},
      {"tol",
       s.ipopt.contains("tol") ? s.ipopt.at("tol").get<double>() : s.tol},
      {"polish_max_move", polish_move},
      {"waypoints_per_face", per_face},
      {"time_ms",
       std::chrono::duration<double, std::milli>(Clock::now() - t0).count()},
  };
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
