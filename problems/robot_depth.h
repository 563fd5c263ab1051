#pragma once

#include <limits>
#include <utility>
#include <vector>

#include "problems/solid.h"

namespace bladepath {

// How deep a step's straight chord p(t) = a + t (b - a), t in [0, 1], runs
// inside a solid of quadric faces: the maximum over t of
// Solid::Penetration(p(t)) = min over faces m of dist(p(t), F_m = 0).
//  - Where the chord is inside is exact: along the chord each F_m is the
//    quadratic F_m(a) + t grad F_m(a).(b - a) + t^2 (b - a)' A_m (b - a), so
//    the inside set is a union of intervals between the roots, where the
//    depth is 0 at both ends.
//  - Inside, the maximum is bracketed by branch and bound. Each sample t_k
//    gives the nearest surface point q_k, on some face m (F_m = 0, outside
//    S), so depth(t) <= f_k(t) = |p(t) - q_k| for every t; where face m is
//    concave (A_m negative semi-definite, {F_m > 0} convex and inside its
//    tangent half-space at q_k) also <= f_k(t) = n_k . (p(t) - q_k), the
//    distance to that tangent plane. On [t_0, t_1] the depth is at most the
//    largest over t of min(f_0, f_1), both convex: at an end or where they
//    meet (f_0^2 - f_1^2 is a quadratic in t), a closed form, tight to
//    second order in the width. The interval with the largest bound is
//    split there until that bound is within kChordDepthTolerance of the
//    deepest sample (or after kChordDepthMaxSamples: still a bound).
// `depth` is that bound plus a round-off allowance (the q_k's residual
// distance off their faces and 1e-15 of the scale): an upper bound on the
// true maximum, and `lower` the deepest sample, so the maximum lies in
// [lower, depth].
// The true maximum is that of the distance to the complement of S, which
// Penetration equals where each face's NearestSurfacePoint is its nearest.
struct ChordDepth {
  double depth = 0.0;  // upper bound on max_t Penetration(p(t))
  double lower = 0.0;  // Penetration at t, the deepest sample
  double t = 0.0;
  // depth - lower <= the tolerance (kChordDepthTolerance, or
  // kBoundedChordDepthTolerance) + round-off
  bool converged = true;
  int samples = 0;  // Penetration evaluations
};
inline constexpr double kChordDepthTolerance = 1e-13;  // m
inline constexpr int kChordDepthMaxSamples = 400;

// Every face of `solid` is a quadric (Face::quadric() not null).
bool AllQuadricFaces(const Solid& solid);

// Requires AllQuadricFaces(solid). With `stop_below`, the refinement also
// stops once the bound is at most that (the answer is then only that upper
// bound, converged false): what a penalty that is zero below it needs.
ChordDepth QuadricChordDepth(
    const Solid& solid, const Vec3& a, const Vec3& b,
    double stop_below = -std::numeric_limits<double>::infinity());

// The same bracket on any solid whose faces' NearestSurfacePoint returns
// points on F = 0 (a lofted blade's), with no roots of F along the chord:
// [0, 1] in kBoundedChordDepthFirstPieces even pieces, then the same
// splitting. An inside sample bounds the depth by |p(t) - q_k| (or its
// tangent plane on a concave quadric face) as above, q_k the nearest of the
// faces' surface points; a sample not inside by |p(t) - p_k| - r_k, r_k the
// largest over faces with F_m(p_k) <= 0 of dist(p_k, F_m = 0) (S lies in
// {F_m >= 0}), so a chord far outside needs no refinement. r_k trusts
// NearestSurfacePoint to find the nearest point of that face (as Penetration
// does inside); the inside bound needs only that q_k lies on its face. Near
// where the chord crosses the surface the bound is first order in the width,
// so the tolerance is coarser than the quadric one. The round-off allowance
// counts a loft face's residual |F(q_k)|, the distance in the section plane
// through q_k to a surface point.
// `stops`, if given, records the refinement's course, from which the depth
// for any larger stop_below is read off without refining again.
struct ChordStops {
  double ran_with = -std::numeric_limits<double>::infinity();  // stop_below
  // At each split: the largest interval bound, which kept it going past
  // ran_with, and the depth returned had it stopped there.
  std::vector<std::pair<double, double>> stops;
  double final_depth = 0.0;
  // The depth BoundedChordDepth returns with this stop_below, the same
  // bits; false where stop_below < ran_with (it may refine further).
  bool DepthAt(double stop_below, double* depth) const;
};
inline constexpr double kBoundedChordDepthTolerance = 1e-6;  // m
inline constexpr int kBoundedChordDepthMaxSamples = 400;
ChordDepth BoundedChordDepth(
    const Solid& solid, const Vec3& a, const Vec3& b,
    double stop_below = -std::numeric_limits<double>::infinity(),
    int max_samples = kBoundedChordDepthMaxSamples,
    ChordStops* stops = nullptr);
inline constexpr int kBoundedChordDepthFirstPieces = 8;

}  // namespace bladepath
