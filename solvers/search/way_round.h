#pragma once

// Which way round the part a path goes, settled without a local solve.
//
// Every path of energy at most E has its middle waypoint where a lower
// bound on the energy of paths through it (the straight bound of each half,
// plus the cost of keeping each half's own middle waypoint outside the
// solid) is at most E. If no such point lies beyond the chord from a path's
// own middle waypoint, no path round the other side can reach E: neither
// the multistart (first_stage.h) nor the discrete program (strategy.h) need
// look there (docs/cut_search.md §3).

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

// The straight line from start to goal dips into the solid by more than
// this x its length (sampled at a quarter, a half and three quarters): the
// path has to bend round the part, and which way is a discrete choice. (A
// chord along one convex face dips by its sagitta, a fraction of a per cent
// on a blade's side.)
inline constexpr double kChordDepthRatio = 0.05;
bool ChordCutsDeep(const Problem& problem);

// A settled result's basin needs no search for another way round: the chord
// cuts deep, the path on the boundary (`on_boundary`, energy `energy`)
// nowhere cuts through the solid (CutSegments), and no path round the other
// side can be lower (OtherSideWithin). A first stage may then stop at it.
bool WayRoundSettled(const Problem& problem,
                     const Eigen::Ref<const Path>& on_boundary, double energy);

}  // namespace bladepath::search
