#pragma once

// The quadric solid types of problem files (cylinder, elliptic_cone,
// cambered_segment, quadrics), each built from quadric faces; the solid-type
// registry (problems/solid_registry.h) starts with them.

#include <string>
#include <utility>
#include <vector>

#include "problems/solid_registry.h"

namespace bladepath {

std::vector<std::pair<std::string, SolidType>> QuadricSolidTypes();

}  // namespace bladepath
