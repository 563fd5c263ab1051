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

}  // namespace

SearchPhaseResult RunSearchPhase(const Problem& problem, LocalSolver& solver,
                                 const SearchPhaseSettings& settings,
                                 const Budget& budget, LocalResult incumbent) {
  SearchPhaseResult out;
  LocalResult& best = out.best;
  best = std::move(incumbent);
  const int n = problem.num_waypoints;
  if (!best.settled || best.path.rows() != n ||
      n > CutSearchSettings{}.max_waypoints ||
      !(settings.cut_search || settings.discrete_start ||
        settings.detour_start) ||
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
  const auto resolve = [&](const Path& start, Effort effort) {
    trial = solver.Resolve(start, effort);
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
          const double e = resolve(*p, Effort::kTrial);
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
  // did not settle); `resolved` (optional) gets its path on the boundary.
  const auto challenge = [&](Path start, double reference, Effort effort,
                             bool* won, Path* resolved) {
    const double e = resolve(start, effort);
    if (resolved != nullptr && std::isfinite(e)) {
      *resolved = solver.OnBoundary(trial);
    }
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
  // The detours' trigger: a segment far longer than the mean that cuts
  // the solid.
  const auto splits = [&](const LocalResult& r) {
    if (!settings.detour_start) return false;
    const Path path =
        settings.split_on_boundary ? solver.OnBoundary(r) : r.path;
    return HasSplit(*problem.solid, path, kSplitLengthRatio,
                    settings.split_depth_ratio);
  };

  const Path on_boundary = solver.OnBoundary(best);
  best.energy = PathEnergy(on_boundary);
  // Which way round the part the path goes is a question where the chord
  // cuts deep, unless the start has answered it (the surface path, whose
  // faces have no sample; a warm start, the caller's choice).
  const bool way_round_asked =
      !settings.way_round_given && ChordCutsDeep(problem);
  // No path round the other side can beat the incumbent (way_round.h).
  // Only a lower incumbent can turn a "no" into a "yes": checked again
  // only then.
  const double checked_at = best.energy;
  bool certified =
      way_round_asked && (settings.way_round_settled ||
                          !OtherSideWithin(problem, on_boundary, best.energy));
  // Then the detours have nothing to find, and where the incumbent nowhere
  // cuts through the solid its basin is clear (WayRoundSettled): neither
  // has the discrete program.
  const bool basin_clear =
      certified && CutSegments(problem, on_boundary).empty();
  // Checked before the cut search moves the jump.
  const bool split = splits(best);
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
      out.resolved_energies.push_back(challenge(d.path, incumbent_energy,
                                                Effort::kTrial,
                                                &out.discrete_won, nullptr));
    }
  }
  // The path jumps through the solid: going round on some side may be
  // cheaper, in a basin the first stage did not reach. From a detour a
  // fixed face assignment can settle with its waypoints bunched on one
  // face, a count the local solver cannot change, so each detour's result
  // may also be re-solved evenly spaced (docs/cut_search.md §3).
  // Which way round the part the path goes is a question whenever the
  // chord from start to goal cuts deep through the solid. The discrete
  // program's coarse answer misses the better way round on cambered parts
  // (docs/cut_search.md §3), and it has no answer where it cannot sample
  // the boundary (faces that are not quadrics), so the detours always give
  // a second opinion then, unless the start has already answered the
  // question (the surface path, a warm start).
  // No question, though, where no path round the other side can be
  // lower than the incumbent.
  const bool detours_on = settings.discrete_start && settings.detour_start;
  if (detours_on && way_round_asked && !certified && best.energy < checked_at) {
    certified = !OtherSideWithin(problem, solver.OnBoundary(best), best.energy);
  }
  const bool which_way_round = detours_on && way_round_asked && !certified;
  const bool split_found = split || (settings.recheck_split && splits(best));
  if (split_found || which_way_round) {
    const double incumbent_energy = best.energy;
    for (Path& start : DetourPaths(problem, n)) {
      if (budget.Exhausted()) break;
      Path resolved;
      // (Only for a path that jumps: the respacing fixes the bunching of a
      // detour that settled on the jump's far side.)
      const bool respace = settings.respace_detours && split_found;
      out.detour_energies.push_back(
          challenge(std::move(start), incumbent_energy, Effort::kDetour,
                    &out.detour_won, respace ? &resolved : nullptr));
      if (resolved.rows() != n || budget.Exhausted()) continue;
      Path spaced = EvenlySpaced(problem, resolved);
      // Re-solved only if it lies in another basin than the detour's own.
      if (LargestWaypointDistance(spaced, resolved) <=
          kAnotherBasinDistance * problem.Size()) {
        continue;
      }
      out.detour_energies.push_back(challenge(std::move(spaced),
                                              incumbent_energy, Effort::kTrial,
                                              &out.detour_won, nullptr));
    }
  }
  if (settings.projected_challenger && !budget.Exhausted()) {
    const double e = resolve(ProjectedStart(problem, n), Effort::kTrial);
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
  (*details)["settled_reuses"] = r.settled_reuses;
  (*details)["discrete_start"] = {
      {"run", d.run},
      {"waypoints", d.waypoints},
      {"samples", d.samples},
      {"candidates", d.candidates},
      {"energy", d.run ? json(d.energy) : json(nullptr)},
      {"resolved_energies", r.resolved_energies},
      {"won", r.discrete_won}};
  (*details)["detour_start"] = {{"energies", r.detour_energies},
                                {"won", r.detour_won}};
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
