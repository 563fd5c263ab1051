#pragma once

#include <string>

#include "problems/blade/blade_shape.h"

namespace bladepath {

// Checks one airfoil's chord-normalised outline and puts it in the order
// blade_shape.h states (trailing edge, suction side, leading edge, pressure
// side, trailing edge). `field` is the yaml path of its coordinates, for
// messages; indices in messages are the file's. Throws InputError when the
// outline has too few points, leaves [0, 1] in x, does not start and end at
// the trailing edge, does not reach the leading edge, encloses no area or
// crosses itself.
void CheckAndOrientAirfoil(AirfoilShape& airfoil, const std::string& field);

}  // namespace bladepath
