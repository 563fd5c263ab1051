#pragma once

#include "problems/problem.h"

namespace bladepath::certify {

// Outside: no free waypoint inside (exact test); on_surface: also within
// 1e-9 m of the boundary (the project's tolerance).
bool IsFeasible(const Problem& problem, const Path& path);

// How far waypoint p is from satisfying the problem's constraint: the
// depth inside, or (on_surface, outside) the largest first-order distance
// to a face it is beyond; only used to choose where to branch.
double Violation(const Problem& problem, const Vec3& p);

}  // namespace bladepath::certify
