#pragma once

// A local polish of the branch and bound's incumbent: a relaxed minimiser
// moved onto the solid is feasible but not stationary, and a gap that is
// the incumbent's makes nodes split needlessly. Only the upper bound uses
// it, and every path it returns passes MakeFeasible's test, so it cannot
// make a bound unsound.
#include "problems/problem.h"

namespace bladepath::certify {

// Newton (SQP) steps on the Lagrangian of the faces each free waypoint lies
// on (outside: within 1e-7 of the part's size, released where the
// multiplier pulls it inwards; on_surface: its nearest face), each step
// moved onto the solid again. True, with the path and its energy, if a
// feasible path (to 1e-9 m) of energy below `energy` is found.
bool PolishPath(const Problem& problem, const Path& path, double energy,
                Path* polished, double* polished_energy);

}  // namespace bladepath::certify
