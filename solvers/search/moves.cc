#include "solvers/search/moves.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bladepath::search {

std::vector<int> CutSegments(const Problem& problem,
                             const Eigen::Ref<const Path>& path) {
  std::vector<int> cuts;
  for (int j = 0; j + 1 < path.rows(); ++j) {
    const Vec3 a = path.row(j).transpose();
    const Vec3 b = path.row(j + 1).transpose();
    const double length = (b - a).norm();
    if (length == 0.0) continue;
    const Vec3 mid = 0.5 * (a + b);
    if (problem.solid->Penetration(mid) > kCutDepthRatio * length) {
      cuts.push_back(j);
    }
  }
  return cuts;
}

std::vector<int> CornerSegments(const Problem& problem,
                                const Eigen::Ref<const Path>& path) {
  const Solid& solid = *problem.solid;
  const double on_surface = 1e-9 * problem.Size();
  const double cos_corner = std::cos(kCornerAngle);
  std::vector<int> face(path.rows(), -1);
  std::vector<Vec3> normal(path.rows(), Vec3::Zero());
  for (int i = 0; i < path.rows(); ++i) {
    const Vec3 p = path.row(i).transpose();
    if (solid.BoundaryDistance(p) > on_surface) continue;
    face[i] = solid.NearestFace(p);
    // Outward is where F decreases.
    normal[i] = -solid.face(face[i]).Gradient(p).normalized();
  }
  std::vector<int> corners;
  for (int j = 0; j + 1 < path.rows(); ++j) {
    if (face[j] < 0 || face[j + 1] < 0) continue;
    if (face[j] != face[j + 1] || normal[j].dot(normal[j + 1]) < cos_corner) {
      corners.push_back(j);
    }
  }
  return corners;
}

bool IsNewFace(const Solid& solid, const Vec3& bridge, const Vec3& a,
               const Vec3& b) {
  const int face = solid.NearestFace(bridge);
  return face != solid.NearestFace(a) && face != solid.NearestFace(b);
}

std::vector<CutMove> CutMoves(const Problem& problem,
                              const Eigen::Ref<const Path>& path,
                              const std::string& preferred) {
  const int last = static_cast<int>(path.rows()) - 1;
  const std::vector<int> cuts = CutSegments(problem, path);
  std::vector<int> breaks = CornerSegments(problem, path);
  breaks.insert(breaks.end(), cuts.begin(), cuts.end());
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  auto row = [&](int i) -> Vec3 { return path.row(i).transpose(); };
  std::vector<CutMove> moves;
  for (size_t k = 0; k < breaks.size(); ++k) {
    const int j = breaks[k];
    std::vector<CutMove> here;
    if (j > 0) here.push_back({j, "retreat", {{j, row(j + 1)}}});
    if (j + 1 < last) here.push_back({j, "advance", {{j + 1, row(j)}}});
    Vec3 bridge;
    const bool is_cut = std::binary_search(cuts.begin(), cuts.end(), j);
    // A bridge onto the face of P_j or P_{j+1} leaves every face's
    // waypoint count as the incumbent, the retreat or the advance has it:
    // only a footprint on a face the jump skips is a new choice.
    if (is_cut &&
        problem.solid->NearestBoundaryPoint(0.5 * (row(j) + row(j + 1)),
                                            &bridge) &&
        IsNewFace(*problem.solid, bridge, row(j), row(j + 1))) {
      if (j > 0) here.push_back({j, "bridge", {{j, bridge}}});
      if (j + 1 < last) here.push_back({j, "bridge", {{j + 1, bridge}}});
    }
    // A lone jump: also try it at either end of the path (every waypoint
    // past it onto this side). The jump's position is a discrete choice
    // whose energy need not fall one shift at a time.
    if (breaks.size() == 1 && is_cut) {
      if (j + 2 < last) {
        CutMove m{j, "to_goal", {}};
        for (int i = j + 1; i < last; ++i) m.moves.emplace_back(i, row(j));
        here.push_back(std::move(m));
      }
      if (j > 1) {
        CutMove m{j, "to_start", {}};
        for (int i = 1; i <= j; ++i) m.moves.emplace_back(i, row(j + 1));
        here.push_back(std::move(m));
      }
    }
    if (k + 1 < breaks.size()) {
      const int j2 = breaks[k + 1];
      if (j2 + 1 < last) {
        here.push_back(
            {j, "run_advance", {{j + 1, row(j)}, {j2 + 1, row(j2)}}});
      }
      if (j > 0) {
        here.push_back(
            {j, "run_retreat", {{j, row(j + 1)}, {j2, row(j2 + 1)}}});
      }
    }
    for (const CutMove& m : here) {
      if (m.kind == preferred) moves.push_back(m);
    }
    for (const CutMove& m : here) {
      if (m.kind != preferred) moves.push_back(m);
    }
  }
  return moves;
}

CutSearchResult SearchCuts(const Problem& problem, const CutSearchSettings& s,
                           double energy, Path* path,
                           const std::function<double(Path*)>& resolve,
                           const std::function<void()>& accept,
                           const std::function<bool()>& stop) {
  CutSearchResult out;
  out.energy = energy;
  std::string preferred;
  bool improved = true;
  while (improved && out.trials < s.max_trials) {
    improved = false;
    for (const CutMove& move : CutMoves(problem, *path, preferred)) {
      if (out.trials >= s.max_trials || stop()) return out;
      Path trial = *path;
      for (const auto& [i, target] : move.moves) {
        trial.row(i) = target.transpose();
      }
      ++out.trials;
      const double e = resolve(&trial);
      out.trial_energies.push_back(e);
      if (e < out.energy * (1.0 - s.min_gain)) {
        out.energy = e;
        *path = std::move(trial);
        ++out.accepted;
        preferred = move.kind;
        accept();
        improved = true;
        break;
      }
    }
  }
  return out;
}

std::vector<OptionSpec> SharedSearchOptionSpecs() {
  using T = OptionSpec::Type;
  return {
      {"search.strategy",
       T::kString,
       "auto",
       {"auto", "search", "global", "none"},
       "auto: global on a cambered segment without a robot block, else "
       "search; search: the first stage and the shared searches; global: "
       "the local solver alone, then a branch and bound over face "
       "assignments that proves a global lower bound to search.gap "
       "(docs/certify.md); none: the local solver alone from the straight "
       "line of eq. 15 (or --init), with no multi-start or searches"},
      {"search.gap",
       T::kDouble,
       0.0,
       {},
       "the relative gap between the best path and the proven lower bound "
       "at which the branch and bound stops; 0 (the default): 1e-9 under "
       "search.strategy=global, the gap at which a result's bound needs no "
       "second proof, and 1e-6 for search.proof"},
      {"search.proof",
       T::kBool,
       true,
       {},
       "before the cut search and discrete start, run the branch "
       "and bound over face assignments from the incumbent; where it proves "
       "the incumbent within search.gap of the global optimum they are "
       "skipped (docs/certify.md)"},
      {"search.cut_search",
       T::kBool,
       true,
       {},
       "move waypoints across each segment that cuts through the solid "
       "while that lowers the energy (docs/cut_search.md)"},
      {"search.discrete_start",
       T::kBool,
       true,
       {},
       "re-solve from the best path over boundary samples (a dynamic "
       "program) if it lies in another basin (docs/cut_search.md)"},
      {"search.reuse_settled",
       T::kBool,
       true,
       {},
       "a run or search trial that reaches a settled result's face "
       "assignment next to its path takes that result instead of "
       "re-deriving it (docs/ipopt.md, docs/ceres.md)"},
      {"search.first_stage",
       T::kString,
       "auto",
       {"auto", "levels", "multistart", "projected"},
       "the first stage before the search phase: auto (the backend's: ipopt "
       "levels, ceres multistart), levels (the projected start coarse to "
       "fine), multistart (push-outs screened at the coarse count) or "
       "projected (the projected start at N) (docs/cut_search.md)"},
      {"search.surface_path",
       T::kBool,
       true,
       {},
       "on a face with its own surface grid (a lofted blade), start from "
       "the grid's shortest path instead of the backend's own starts "
       "(docs/cut_search.md)"},
  };
}

}  // namespace bladepath::search
