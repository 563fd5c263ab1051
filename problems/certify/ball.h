#pragma once

#include "problems/certify/dual_bound.h"

namespace bladepath::certify {

// The exact Cauchy-Schwarz bound E >= |p_i - s|^2 / i + |g - p_i|^2 / (n - i)
// (n segments, i before p_i) confines waypoint i of every path with
// E <= energy to a ball about the straight line's point i. True if, proven
// with rounding allowances, the ball misses face `face`'s constraint set
// ({F <= 0}, or {F = 0} on_surface), so every path of an assignment that
// puts `free_waypoint` on that face has E > energy. Any quadric: F over the
// ball is at least F(c) - |grad F(c)| r + min(0, lambda_min(A)) r^2, with
// lambda_min bounded below by Gershgorin's discs.
bool BallExcludes(const QuadricPath& qp, int free_waypoint, int face,
                  double energy);

// BallExcludes for every free waypoint i and every face m != sigma[i], each
// waypoint's ball computed once: every other assignment has E > energy.
bool BallExcludesOtherFaces(const QuadricPath& qp, const Assignment& sigma,
                            double energy);

// The same ball's range of a.p (a as stored): every path with E <= energy
// has a.p_i in [lo, hi], proven with rounding allowances (the range a
// spatial split starts from).
bool BallRange(const QuadricPath& qp, int free_waypoint, const Vec3& a,
               double energy, double* lo, double* hi);

}  // namespace bladepath::certify
