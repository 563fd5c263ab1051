#pragma once

#include "problems/blade/blade_shape.h"

namespace bladepath {

// A blunt trailing edge drawn through one point at x = 1 (docs/blades.md,
// "windIO input"): the outline starts and ends at that point, and its first
// and last segments are the closing segment's halves, steep to the chord and
// meeting the sides in corners (each turning by more than 30 degrees, within
// 0.001 chords of x = 1). The sides then end at those corners: splined
// through them, a corner rings over the knots next to it. Drops the point
// (both ends) and stretches x about the nose so that the farther corner lies
// at x = 1, and returns true; any other outline is left as given. The points
// must be oriented (blade_shape.h).
bool OpenDrawnTrailingEdge(AirfoilShape& airfoil);

}  // namespace bladepath
