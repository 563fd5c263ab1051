#pragma once

#include "problems/blade/blade_shape.h"

namespace bladepath {

// A leading edge sharper than its own flanks say, the mark of an outline
// re-interpolated onto a fixed x grid (docs/blades.md, "windIO input"). Fits
// x - x_le as a quartic in y - y_le through the leading-edge point to the
// flank points between 0.001 and 0.02 chords aft of it; where the
// curvature of the circle through the leading-edge point and its neighbours
// exceeds 5 times the fit's, replaces x by the fit within 0.001 chords,
// blended smoothly (C2 weight) back to the data at 0.02 chords, y kept, and
// returns true. Noses it cannot judge (fewer than 3 flank points a side) are
// left as given. The points need not be oriented yet.
bool RefitSpikyNose(AirfoilShape& airfoil);

}  // namespace bladepath
