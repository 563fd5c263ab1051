#pragma once

#include <string>
#include <vector>

#include "problems/blade/blade_loft.h"
#include "problems/blade/part_fit.h"
#include "problems/solid.h"

namespace bladepath {

// The paper's division of a blade by curvature (its Table 1), found on a
// lofted windio_blade solid: the circular root, the transition to the
// largest chord, the middle and the tip.
struct BladeRegion {
  std::string name;
  double s0 = 0.0, s1 = 0.0;
};

struct RegionOptions {
  double root_tolerance = 0.02;  // radius spread / mean radius of a section
  double tip_start = 0.9;        // span where the tip region begins
};

// The blade's loft face; throws InputError(field) if the solid is not a
// windio_blade.
const BladeLoftFace& LoftOf(const Solid& solid, const std::string& field);

// Regions on [0, 1] in span order.
std::vector<BladeRegion> FindRegions(const BladeLoftFace& loft,
                                     const RegionOptions& options);

// Sections of the loft at `spans` spans from s0 to s1, `points` points a side
// from the leading to the trailing edge.
std::vector<SurfaceSection> SampleSections(const BladeLoftFace& loft, double s0,
                                           double s1, int spans, int points);

}  // namespace bladepath
