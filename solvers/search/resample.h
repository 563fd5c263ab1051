#pragma once

// Paths at another waypoint count, for coarse-to-fine solves and starts.

#include "problems/problem.h"

namespace bladepath::search {

// The straight line of eq. 15 at `num_waypoints` (the problem's own N in
// StraightLinePath).
Path StraightLineAt(const Problem& problem, int num_waypoints);

// Piecewise-linear resampling of a path to n waypoints, uniform in index
// (waypoint i of n sits at index i (m - 1) / (n - 1) of the m given); the
// end points are kept exactly.
Path ResampleByIndex(const Eigen::Ref<const Path>& path, int n);

// Piecewise-linear resampling of a path to n waypoints at equal arc length
// along it; the end points are kept exactly.
Path ResampleByLength(const Eigen::Ref<const Path>& path, int n);

}  // namespace bladepath::search
