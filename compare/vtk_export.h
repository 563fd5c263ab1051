#pragma once

#include <array>
#include <string>
#include <vector>

#include "compare/figures.h"
#include "problems/solid.h"

namespace bladepath::compare {

// A triangulated boundary: vertices and triangles (indices into vertices),
// each triangle ordered so that its normal points out of the solid.
struct SurfaceMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// The boundary of any solid, by marching tetrahedra on min_m F_m (> 0
// inside) over its bounding box with `cells` cells per axis. Each vertex is
// found by bisection on its grid edge, so it lies on the boundary to round-off
// whatever the face type; detail finer than a cell may be lost.
SurfaceMesh TessellateBoundary(const Solid& solid, int cells);

// VTK XML PolyData (ASCII, .vtp, for ParaView): the surface as polygons, each
// path as a line and its waypoints as vertices. Cell data "path" is the
// path's index, -1 on the surface; field data "path_labels" names the paths.
std::string PolyDataXml(const SurfaceMesh& surface,
                        const std::vector<LabelledPath>& paths);

}  // namespace bladepath::compare
