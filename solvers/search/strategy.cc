#include "solvers/search/strategy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "problems/certify/result_bound.h"
#include "problems/metrics.h"
#include "solvers/search/way_round.h"

namespace bladepath::search {

using nlohmann::json;

namespace {

// A challenger within this relative energy of the incumbent has come back
// to the incumbent's optimum.
constexpr double kSameOptimum = 1e-9;

}  // namespace

SearchPhaseSettings DefaultSearchPhaseSettings() { return {}; }

bool WayRoundGiven(std::string_view init) {
  return init == "surface_path" || init == "warm_start";
}

namespace {

// The discrete structure of a path: each waypoint's nearest face, then
// the segments that cut the solid (a jump and a wrap on one face differ).
std::vector<int> Structure(const Problem& problem, const Path& path) {
  std::vector<int> s(path.rows());
  for (int i = 0; i < path.rows(); ++i) {
    s[i] = problem.solid->NearestFace(path.row(i).transpose());
  }
  const std::vector<int> cuts = CutSegments(problem, path);
  s.insert(s.end(), cuts.begin(), cuts.end());
  return s;
}

// A robot's unsettled incumbent (its local solve ended infeasible) whose
// step cuts through the solid between two faces may lack a footprint on the
// face between them (middle's flat trailing edge, for a foot the corners'
// chords do not clear): a re-solve from each cut's bridge move (CutMoves)
// until one settles, which then stands in for the incumbent.
constexpr int kMaxBridgeRepairs = 4;

bool RepairByBridge(const Problem& problem, LocalSolver& solver,
                    const Budget& budget, LocalResult* best, int* trials) {
  for (const CutMove& move : CutMoves(problem, best->path)) {
    if (move.kind != "bridge") continue;
    if (*trials >= kMaxBridgeRepairs || budget.Exhausted()) return false;
    Path start = best->path;
    for (const auto& [i, target] : move.moves) {
      start.row(i) = target.transpose();
    }
    ++*trials;
    LocalResult trial = solver.Resolve(start);
    if (trial.settled) {
      *best = std::move(trial);
      return true;
    }
  }
  return false;
}

}  // namespace

SearchPhaseResult RunSearchPhase(const Problem& problem, LocalSolver& solver,
                                 const SearchPhaseSettings& settings,
                                 const Budget& budget, LocalResult incumbent) {
  SearchPhaseResult out;
  LocalResult& best = out.best;
  best = std::move(incumbent);
  const int n = problem.num_waypoints;
  if (!best.settled && problem.robot && settings.cut_search &&
      best.path.rows() == n && n <= CutSearchSettings{}.max_waypoints &&
      !budget.Exhausted()) {
    out.ran = out.bridge_repaired =
        RepairByBridge(problem, solver, budget, &best, &out.bridge_trials);
  }
  if (!best.settled || best.path.rows() != n ||
      n > CutSearchSettings{}.max_waypoints ||
      !(settings.cut_search || settings.discrete_start ||
        settings.proof_search) ||
      budget.Exhausted()) {
    out.settled_reuses = solver.settled_reuses();
    return out;
  }
  // The path's own assignment, else a node-limited branch and bound: a
  // proof that costs about one re-solve up to 60 free waypoints (the dual
  // ascent's cost grows faster than a re-solve's above).
  certify::ResultBoundOptions proof;
  proof.max_free_dual = proof.max_free_branch;
  const bool provable = settings.proof_search && n - 2 <= proof.max_free_branch;
  if (provable) {
    const certify::ResultBound bound =
        certify::BoundFromPath(problem, solver.OnBoundary(best), proof);
    out.certified_bound = bound.lower_bound;
    out.certified_method = bound.method;
    out.certified_nodes = bound.nodes;
    if (best.energy - bound.lower_bound <= kCertifiedStop * best.energy) {
      out.certified_stop = true;
      out.settled_reuses = solver.settled_reuses();
      return out;
    }
  }
  out.ran = true;
  if (provable) {
    out.proof =
        RunProofSearch(problem, solver, budget, settings.proof_gap, &best);
    if (out.proof.certified) {
      out.settled_reuses = solver.settled_reuses();
      return out;
    }
  }
  const auto exhausted = [&] { return budget.Exhausted(); };
  std::vector<Path> solved;  // every settled re-solve, for the challengers
  LocalResult trial;         // the last re-solve
  // The judged energy of a re-solve from `start`, +inf if it did not settle.
  const auto resolve = [&](const Path& start) {
    trial = solver.Resolve(start);
    if (!trial.settled) return std::numeric_limits<double>::infinity();
    solved.push_back(settings.solved_on_boundary ? solver.OnBoundary(trial)
                                                 : trial.path);
    return trial.energy;
  };
  const auto search = [&](LocalResult* branch) {
    if (!settings.cut_search) return;
    Path start = branch->path;
    const CutSearchResult r = SearchCuts(
        problem, CutSearchSettings{}, branch->energy, &start,
        [&](Path* p) {
          const double e = resolve(*p);
          *p = trial.path;
          return e;
        },
        [&] { *branch = std::move(trial); }, exhausted);
    branch->energy = r.energy;
    out.cuts.trials += r.trials;
    out.cuts.accepted += r.accepted;
  };
  // A re-solve from another basin's start: a result within
  // kChallengerSearchMargin of `reference` gets the cut search too, and
  // replaces the best if lower. Returns the re-solve's energy (null if it
  // did not settle).
  const auto challenge = [&](const Path& start, double reference, bool* won) {
    const double e = resolve(start);
    if (e <= reference * (1.0 + kChallengerSearchMargin)) {
      LocalResult challenger = std::move(trial);
      search(&challenger);
      if (challenger.energy < best.energy * (1.0 - 1e-12)) {
        best = std::move(challenger);
        *won = true;
      }
    }
    return std::isfinite(e) ? json(e) : json(nullptr);
  };
  const Path on_boundary = solver.OnBoundary(best);
  best.energy = PathEnergy(on_boundary);
  // Which way round the part the path goes is a question where the chord
  // cuts deep, unless the start has answered it (the surface path, whose
  // faces have no sample; a warm start, the caller's choice).
  const bool way_round_asked =
      !settings.way_round_given && ChordCutsDeep(problem);
  // No path round the other side can beat the incumbent (way_round.h).
  const bool certified =
      way_round_asked && (settings.way_round_settled ||
                          !OtherSideWithin(problem, on_boundary, best.energy));
  // Then, where the incumbent nowhere cuts through the solid, its basin is
  // clear (WayRoundSettled): the discrete program has nothing to find.
  const bool basin_clear =
      certified && CutSegments(problem, on_boundary).empty();
  search(&best);
  if (settings.discrete_start && !basin_clear && !budget.Exhausted()) {
    const Path incumbent_path = solver.OnBoundary(best);
    const std::vector<DiscreteStart> found =
        DiscretePaths(problem, DiscreteStartSettings{}, best.energy);
    out.discrete = found.front();
    const double incumbent_energy = best.energy;
    const std::vector<int> incumbent_structure =
        Structure(problem, incumbent_path);
    for (const DiscreteStart& d : found) {
      if (budget.Exhausted() ||
          !IsChallenger(problem, d, incumbent_path, solved)) {
        continue;
      }
      // A path with the structure of one already solved is that face
      // assignment and those jumps again, from another start.
      const std::vector<int> structure = Structure(problem, d.path);
      const bool known =
          structure == incumbent_structure ||
          std::any_of(solved.begin(), solved.end(), [&](const Path& p) {
            return structure == Structure(problem, p);
          });
      if (known) continue;
      out.resolved_energies.push_back(
          challenge(d.path, incumbent_energy, &out.discrete_won));
    }
  }
  if (settings.projected_challenger && !budget.Exhausted()) {
    const double e = resolve(ProjectedStart(problem, n));
    if (std::isfinite(e)) {
      out.projected_energy = e;
      LocalResult challenger = std::move(trial);
      // Back at the incumbent's energy it is the incumbent's optimum (the
      // usual case): nothing new to search.
      const bool elsewhere =
          std::abs(e - best.energy) > kSameOptimum * best.energy;
      if (elsewhere && e <= best.energy * (1.0 + kChallengerSearchMargin)) {
        search(&challenger);
      }
      if (challenger.energy < best.energy * (1.0 - 1e-12)) {
        best = std::move(challenger);
        out.projected_won = true;
      }
    }
  }
  out.settled_reuses = solver.settled_reuses();
  return out;
}

void WriteSearchDetails(const SearchPhaseResult& r, json* details) {
  const DiscreteStart& d = r.discrete;
  (*details)["cut_search"] = {{"trials", r.cuts.trials},
                              {"accepted", r.cuts.accepted}};
  if (r.bridge_trials > 0) {
    (*details)["bridge_repair"] = {{"trials", r.bridge_trials},
                                   {"settled", r.bridge_repaired}};
  }
  (*details)["settled_reuses"] = r.settled_reuses;
  (*details)["discrete_start"] = {
      {"run", d.run},
      {"waypoints", d.waypoints},
      {"samples", d.samples},
      {"candidates", d.candidates},
      {"energy", d.run ? json(d.energy) : json(nullptr)},
      {"resolved_energies", r.resolved_energies},
      {"won", r.discrete_won}};
  (*details)["projected_start"] = {{"energy", r.projected_energy},
                                   {"won", r.projected_won}};
  (*details)["proof_search"] = ProofSearchDetails(r.proof);
  if (std::isfinite(r.certified_bound)) {
    (*details)["certified_stop"] = {{"stopped", r.certified_stop},
                                    {"lower_bound", r.certified_bound}};
  }
}

void ApplyPhaseBound(const SearchPhaseResult& r, SolveResult* result) {
  const bool proof = r.proof.run && r.proof.lower_bound > r.certified_bound;
  const double bound = proof ? r.proof.lower_bound : r.certified_bound;
  if (!std::isfinite(bound) || result->lower_bound >= bound) return;
  result->lower_bound = bound;
  result->lower_bound_method = proof ? "proof_search" : r.certified_method;
  result->details["lower_bound"] = {
      {"method", result->lower_bound_method},
      {"nodes", proof ? r.proof.nodes : r.certified_nodes}};
}

}  // namespace bladepath::search
