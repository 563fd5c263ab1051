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
//   - warm: the caller's own path (WarmStart).
#include <vector>

#include "problems/problem.h"
#include "problems/types.h"

namespace bladepath::search {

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

// --init: N finite waypoints (else InputError naming "init"), with the
// problem's own end points (held fixed).
Path WarmStart(const Problem& problem, const Path& given);

}  // namespace bladepath::search
