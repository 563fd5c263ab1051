#pragma once

// Every start path a backend can begin a local solve from, in one place, so
// that a difference between backends is a difference of solvers, not of
// starts:
//   - straight: the paper's straight line (eq. 15), StraightLinePath in
//     problems/problem.h (search::StraightLineAt at another waypoint count);
//   - projected: the straight line with every waypoint that must move put on
//     the nearest point of its nearest face (ProjectedStart);
//   - push-outs: the straight line, its nearest boundary points, and the
//     straight line pushed out sideways in evenly spaced directions
//     (PushOutPaths);
//   - detours: polylines round the part on four sides, for a path that jumps
//     through the solid (DetourPaths, triggered by HasSplit);
//   - evenly spaced: a solved path's polyline with its waypoints at equal arc
//     length (EvenlySpaced).
// See docs/cut_search.md §3 for why the detours and their evenly spaced
// re-solves exist.
#include <vector>

#include "problems/problem.h"
#include "problems/types.h"

namespace bladepath::search {

// A segment longer than this x the mean, whose midpoint lies deeper inside
// than kSplitDepthRatio x its length, splits a path across the solid.
inline constexpr double kSplitLengthRatio = 4.0;
inline constexpr double kSplitDepthRatio = 0.25;

// True if a path is split across the solid (for the projected straight line:
// start and goal nearly "antipodal", the side it went round a coin toss): a
// segment longer than `length_ratio` times the mean whose midpoint lies
// deeper than `depth_ratio` times its length inside the solid.
bool HasSplit(const Solid& solid, const Eigen::Ref<const Path>& path,
              double length_ratio = kSplitLengthRatio,
              double depth_ratio = kSplitDepthRatio);

// Every waypoint that must move (inside ones; all of them for on_surface)
// onto the nearest point of its nearest face, end points excepted.
void ProjectOntoNearestFaces(const Problem& problem, Path* path);

// The projected start: the straight line (eq. 15) at `num_waypoints` with
// every waypoint that must move (inside the solid; every waypoint for
// "on_surface") replaced by the nearest point of the boundary. For an
// interior point that is the nearest point of the nearest face, so the path
// starts on the side of the solid the straight line passes closest to: the
// shorter way around.
Path ProjectedStart(const Problem& problem, int num_waypoints);

// The push-out starts, in this order: the straight line itself (a backend
// that pushes inside waypoints out through their nearest face finds basins
// from it on thin parts that the others miss); the straight line with every
// inside waypoint moved to its nearest boundary point (Solid::ProjectOutside);
// and, for each of `directions` evenly spaced directions perpendicular to the
// chord, the straight line with every inside waypoint pushed out along it
// (left out if some waypoint cannot leave the solid that way).
std::vector<Path> PushOutPaths(const Problem& problem, int num_waypoints,
                               int directions);

// The polylines start -> M -> goal with M the chord's midpoint moved by half
// the part's size along +-u and +-v (u, v orthonormal, perpendicular to the
// chord), sampled uniformly in length and projected by
// ProjectOntoNearestFaces. Each goes round the solid on a different side.
std::vector<Path> DetourPaths(const Problem& problem, int num_waypoints);

// The same polyline with its waypoints moved to equal arc length along it
// (end points fixed), then projected by ProjectOntoNearestFaces. A path
// solved with a fixed face assignment can settle with its waypoints bunched
// on one face (a count the smooth problem cannot change); at the optimum
// the segments are about equally long.
Path EvenlySpaced(const Problem& problem, const Eigen::Ref<const Path>& path);

// --init: N finite waypoints (else InputError naming "init"), with the
// problem's own end points (held fixed).
Path WarmStart(const Problem& problem, const Path& given);

}  // namespace bladepath::search
