#pragma once

// Which face holds each waypoint in a local solve: the smooth stand-in for
// the disjunction "outside some face" (outside) or "on the boundary"
// (on_surface). Every backend's local solver takes one, and the searches
// and the settled-result cache compare them.

#include <vector>

namespace bladepath::search {

struct WaypointFace {
  int face = 0;
  // Held on the face: its constraint is imposed as F = 0 (an Ipopt
  // equality, an active Ceres penalty) rather than only F <= 0. Only
  // "outside" distinguishes the two.
  bool held = false;
};

// Entry i belongs to waypoint i; entries 0 and N-1 (the fixed ends) unused.
using FaceAssignment = std::vector<WaypointFace>;

// The same size, and the same face and hold at every free waypoint.
bool SameAssignment(const FaceAssignment& a, const FaceAssignment& b);

}  // namespace bladepath::search
