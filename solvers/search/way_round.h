#pragma once

// Which way round the part a path goes, settled without a local solve.
//
// Every path of energy at most E has its middle waypoint where a lower
// bound on the energy of paths through it (the straight bound of each half,
// plus the cost of keeping each half's own middle waypoint outside the
// solid) is at most E. If no such point lies beyond the chord from a path's
// own middle waypoint, no path round the other side can reach E: the
// detours that would ask (strategy.h) have nothing to find there
// (docs/cut_search.md §3).

#include "problems/problem.h"

namespace bladepath::search {

// False only if no feasible point beyond the plane through the chord that
// faces away from `path`'s middle waypoint can be the middle waypoint of a
// path of energy at most `bound`. The half-space is searched by octree
// cells down to 1/64 of the straight bound's ball; a cell is ruled out only
// if it lies on the path's side, deeper inside the solid than its
// half-diagonal, or where the energy bound over the whole cell exceeds
// `bound` (Solid::Penetration is a distance, so 1-Lipschitz), and a cell
// still open at the finest level counts as feasible. So "false" is a
// certificate, and "true" may be a false alarm.
bool OtherSideWithin(const Problem& problem, const Eigen::Ref<const Path>& path,
                     double bound);

}  // namespace bladepath::search
