#pragma once

// Starts that go round the part on a chosen side, for a path that jumps
// through the solid where going round may be cheaper (docs/cut_search.md).
// Shared by the Ipopt backend (its first-level multi-start) and the Ceres
// backend (challengers after its own solve).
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

}  // namespace bladepath::search
