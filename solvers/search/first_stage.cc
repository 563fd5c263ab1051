#include "solvers/search/first_stage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "problems/metrics.h"
#include "solvers/search/moves.h"
#include "solvers/search/starts.h"
#include "solvers/search/way_round.h"

namespace bladepath::search {
namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Finalists are the best screened candidates of distinct basins; equal
// screened energies (within kSameBasin) mean the same basin. A distinct
// finalist within kRefineMargin of the best is refined at N too: a coarse
// path cuts corners (a cap's edge, a thin edge) that a fine one cannot.
constexpr int kFinalists = 2;
constexpr double kSameBasin = 1e-6;
constexpr double kRefineMargin = 0.25;

json EnergyJson(double e) { return std::isfinite(e) ? json(e) : json(nullptr); }

FirstStageResult Multistart(const Problem& problem, Backend& backend,
                            int directions, const Budget& budget) {
  const int n = problem.num_waypoints;
  const std::vector<int> counts = backend.LevelCounts(n);
  const int nc = counts.front();
  // The projected start first, where it already settles which way round
  // (WayRoundSettled at its own energy, a looser bound than the optimum's):
  // if its result still does, there is nothing to choose; otherwise it
  // competes with the finalists. (Only up to the searches' waypoint limit:
  // above it the search phase does not run, and the bound's checks along
  // the path cost more than they save.)
  FirstStageResult projected;
  bool try_projected = false;
  if (n <= CutSearchSettings{}.max_waypoints) {
    const Path start = ProjectedStart(problem, n);
    try_projected = WayRoundSettled(problem, start, PathEnergy(start));
  }
  if (try_projected) {
    projected =
        RunLevels(backend, ProjectedStart(problem, nc), counts, "projected");
    const LocalResult& r = projected.incumbent;
    if (r.settled &&
        WayRoundSettled(problem, backend.OnBoundary(r), backend.Energy(r))) {
      projected.way_round_settled = true;
      return projected;
    }
  }
  // Screening: a few iterations each; only the most promising finalists
  // are run to convergence (most candidates share a basin, and the ones
  // that wander over a cap or an edge are the slow ones).
  std::vector<Path> candidates = PushOutPaths(problem, nc, directions);
  std::vector<double> screened(candidates.size(), kInf);
  for (size_t k = 0; k < candidates.size() && !budget.Exhausted(); ++k) {
    screened[k] = backend.Screen(&candidates[k]);
  }
  std::vector<int> order(candidates.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return screened[a] < screened[b]; });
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
  json energies = json::object();
  json merged = json::array();
  std::vector<std::pair<double, int>> finalists;  // coarse energy, index
  int chosen = -1;
  double best_coarse = kInf;
  const Path* first = nullptr;
  for (const int k : picked) {
    if (budget.Exhausted()) break;
    const Tightened t = backend.Tighten(&candidates[k], first);
    if (t.merged) {
      merged.push_back(k);
      continue;
    }
    energies[std::to_string(k)] = EnergyJson(t.energy);
    if (std::isfinite(t.energy)) finalists.emplace_back(t.energy, k);
    if (t.energy < best_coarse) {
      best_coarse = t.energy;
      chosen = k;
    }
    if (first == nullptr && std::isfinite(t.energy)) first = &candidates[k];
  }
  json screened_json = json::array();
  for (double e : screened) screened_json.push_back(EnergyJson(e));
  if (chosen < 0) chosen = order.empty() ? 0 : order[0];
  std::vector<int> refine = {chosen};
  for (const auto& [e, k] : finalists) {
    if (k != chosen && e > best_coarse * (1.0 + kSameBasin) &&
        e <= best_coarse * (1.0 + kRefineMargin)) {
      refine.push_back(k);
    }
  }
  FirstStageResult out;
  out.init = "multistart";
  // A push-out won, not the straight line or its projection (PushOutPaths'
  // first two): the chord's own basin at N is still untried.
  out.projected_challenger = chosen > 1;
  json refined = json::array();
  for (size_t k = 0; k < refine.size(); ++k) {
    if (k > 0 && budget.Exhausted()) break;
    LocalResult coarse;
    coarse.path = candidates[refine[k]];
    bool stop = false;
    LocalResult r = backend.RefineTo(coarse, n, &stop);
    refined.push_back(EnergyJson(backend.Energy(r)));
    if (k == 0 || (!backend.Failed(r) &&
                   (backend.Failed(out.incumbent) ||
                    backend.Energy(r) < backend.Energy(out.incumbent)))) {
      out.incumbent = std::move(r);
      out.stop = stop;
    }
  }
  // The projected start, solved already, competes with the finalists.
  const LocalResult& p = projected.incumbent;
  const bool projected_won =
      try_projected && p.settled &&
      (backend.Failed(out.incumbent) ||
       backend.Energy(p) < backend.Energy(out.incumbent));
  if (projected_won) {
    out.incumbent = std::move(projected.incumbent);
    out.stop = projected.stop;
  }
  out.multistart = {{"coarse_waypoints", nc},
                    {"candidates", candidates.size()},
                    {"chosen", chosen},
                    {"screened_energies", screened_json},
                    {"merged_finalists", merged},
                    {"finalist_energies", energies},
                    {"refined_energies", refined},
                    {"projected_won", projected_won}};
  return out;
}

}  // namespace

FirstStageResult RunLevels(Backend& backend, const Path& start,
                           const std::vector<int>& counts,
                           const std::string& init) {
  FirstStageResult out;
  out.init = init;
  out.incumbent = backend.SolveAt(start, &out.stop);
  for (size_t k = 1; k < counts.size() && !out.stop; ++k) {
    out.incumbent = backend.RefineTo(out.incumbent, counts[k], &out.stop);
  }
  return out;
}

FirstStageResult RunFirstStage(const Problem& problem, Backend& backend,
                               FirstStage stage, int directions,
                               const Budget& budget) {
  const int n = problem.num_waypoints;
  switch (stage) {
    case FirstStage::kLevels: {
      const std::vector<int> counts = backend.LevelCounts(n);
      return RunLevels(backend, ProjectedStart(problem, counts.front()), counts,
                       "levels");
    }
    case FirstStage::kMultistart:
      return Multistart(problem, backend, directions, budget);
    case FirstStage::kProjected:
      return RunLevels(backend, ProjectedStart(problem, n), {n}, "projected");
  }
  return {};
}

}  // namespace bladepath::search
