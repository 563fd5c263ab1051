#pragma once

// A global start on faces that sample themselves on a grid of their own
// parameters (a lofted blade; Face::SampleGrid): the shortest path from
// start to goal over the grid's graph, found by A*. On a face that is not
// a quadric the discrete program has no sample, and which way a long path
// runs over a curved, twisted surface is a choice the local solvers cannot
// make: every local optimum is a geodesic, and there can be several.
// The grid's shortest path lies near the shortest geodesic, whose basin
// the local solver then finds (docs/cut_search.md).

#include <nlohmann/json.hpp>

#include "problems/problem.h"

namespace bladepath::search {

struct SurfacePathSettings {
  // Waypoints of the path returned; 0: the problem's N.
  int num_waypoints = 0;
  // Grid spacing, x the part's size (its bounding box's diagonal).
  double spacing_ratio = 2e-3;
};

struct SurfacePath {
  bool run = false;     // false: no face of the solid samples a grid
  int face = -1;        // the face whose grid was searched
  int nodes = 0;        // grid points evaluated
  int visited = 0;      // nodes A* settled
  double length = 0.0;  // of the grid path, start and goal included
  Path path;            // at num_waypoints, evenly spaced by arc length,
                        // interior waypoints on the boundary
};

// The grid path of the first face that samples one. Start and goal join the
// grid at their nearest grid points.
SurfacePath ShortestSurfacePath(const Problem& problem,
                                const SurfacePathSettings& s = {});

// The details entry "surface_path" of a solve that started from it.
nlohmann::json SurfacePathDetails(const SurfacePath& r);

}  // namespace bladepath::search
