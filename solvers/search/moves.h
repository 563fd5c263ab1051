#pragma once

// A discrete local search that both constrained backends share: where a
// segment of the path cuts through the solid (it jumps across a thin edge, or
// across the trailing edge between the suction and pressure faces), how many
// waypoints lie on each side of the jump is a discrete choice. A smooth local
// solver cannot change it: to move the jump, a waypoint would have to travel
// round the edge, against the energy. Such local optima differ by percent
// (docs/cut_search.md). The search moves one waypoint across each cut, has
// the backend re-solve from there, and keeps any move that lowers the energy.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "problems/problem.h"
#include "problems/solver.h"

namespace bladepath::search {

// A segment P_j -> P_{j+1} "cuts" the solid if its midpoint lies deeper
// inside than this fraction of its length. Between neighbours on a smooth
// convex face the depth is about kappa |d|^2 / 8, so this is a turn of more
// than about 45 degrees per segment.
inline constexpr double kCutDepthRatio = 0.1;

// Indices j of the segments P_j -> P_{j+1} that cut the solid.
std::vector<int> CutSegments(const Problem& problem,
                             const Eigen::Ref<const Path>& path);

// Indices j of the segments P_j -> P_{j+1} that turn a corner: both ends on
// the boundary (within 1e-9 x the part's size), on different faces, or with
// outward normals more than kCornerAngle apart (round a thin edge, where a
// jump through the solid may be the better choice).
inline constexpr double kCornerAngle = M_PI / 3.0;
std::vector<int> CornerSegments(const Problem& problem,
                                const Eigen::Ref<const Path>& path);

// A bridge point is worth a trial only on a face other than the nearest
// faces of both ends of the jump (docs/cut_search.md).
bool IsNewFace(const Solid& solid, const Vec3& bridge, const Vec3& a,
               const Vec3& b);

// One trial: each listed waypoint moved to its target (a boundary point or
// a neighbour's position, taken from the path before the move).
struct CutMove {
  int cut = 0;       // the segment j the move is about
  std::string kind;  // "advance", "retreat", "bridge", "run_advance", ...
  std::vector<std::pair<int, Vec3>> moves;  // waypoint, target
};

// The trials, in this order, at every break j (a cut, or a corner):
// "retreat" (P_j onto P_{j+1}: the break moves one segment back) and
// "advance" (P_{j+1} onto P_j: one segment on); at a cut also "bridge" (P_j,
// then P_{j+1}, onto the boundary point nearest the segment's midpoint: a new
// footprint inside the jump, e.g. on a flat trailing edge) if that point
// lies on a face neither end is on (IsNewFace). For two
// consecutive breaks, "run_advance" and "run_retreat" move both at once: the
// run between them shifts by one waypoint, as one shift alone may raise the
// energy where the pair lowers it. Fixed end points never move. `preferred`
// (a kind) is listed first at every break: what worked last time.
std::vector<CutMove> CutMoves(const Problem& problem,
                              const Eigen::Ref<const Path>& path,
                              const std::string& preferred = "");

struct CutSearchSettings {
  int max_trials = 32;      // re-solves the search may spend
  int max_waypoints = 200;  // above this a one-waypoint shift is noise
  // A move is kept if it lowers the energy by more than this, relative.
  double min_gain = 1e-10;
};

struct CutSearchResult {
  int trials = 0;    // re-solves run
  int accepted = 0;  // moves kept
  double energy = 0.0;
  std::vector<double> trial_energies;  // in the order run (inf: failed)
};

// Greedy first-improvement descent. `resolve` re-solves in place from a trial
// path and returns the judged energy of its result (the path it leaves must
// be feasible), or +inf if the re-solve failed; `accept` is called after a
// move is kept (the backend keeps its own state of that solve). `stop` is
// polled between trials (a time or iteration budget).
CutSearchResult SearchCuts(const Problem& problem, const CutSearchSettings& s,
                           double energy, Path* path,
                           const std::function<double(Path*)>& resolve,
                           const std::function<void()>& accept,
                           const std::function<bool()>& stop);

// The options `search.strategy` ("auto", "search", "global" or "none": the
// local solver alone), `cut_search` and `discrete_start` (both default true), as every
// backend that runs the shared searches declares them.
std::vector<OptionSpec> SharedSearchOptionSpecs();

}  // namespace bladepath::search
