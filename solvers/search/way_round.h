#pragma once

// Which way round the part a path goes, settled without a local solve.
//
// Waypoint i of any path with energy at most E lies in a ball about the
// straight line's point c_i (discrete_program.h gives the radius). If the
// half of the middle waypoint's ball on the other side of the chord from a
// path's own middle waypoint holds no feasible point, no path round the other
// side can reach E: the detours that would ask (strategy.h) have nothing to
// find there (docs/cut_search.md §3).

#include "problems/problem.h"

namespace bladepath::search {

// False only if no feasible point lies in the half of the middle waypoint's
// ball, for energy `bound`, beyond the plane through the chord that faces
// away from `path`'s middle waypoint. The half-ball is searched by octree
// cells down to 1/64 of its radius; a cell is ruled out only if it lies
// outside the half-ball or its centre is deeper inside the solid than its
// half-diagonal (Solid::Penetration is a distance), and a cell still open
// at the finest level counts as feasible. So "false" is a certificate, and
// "true" may be a false alarm near the half-ball's rim.
bool OtherSideWithin(const Problem& problem, const Eigen::Ref<const Path>& path,
                     double bound);

}  // namespace bladepath::search
