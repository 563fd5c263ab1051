#pragma once

#include <string>
#include <vector>

#include "problems/blade/blade_interp.h"
#include "problems/blade/blade_shape.h"

namespace bladepath {

// An airfoil's y at the loft's phi knots x_k = (1 + cos phi_k) / 2, phi_k =
// 2 pi k / knots (docs/blades.md, "Sections"): entry 0 the suction side's
// trailing-edge point, `knots` the pressure side's. The outline is
// interpolated by C2 cubic splines x(t), y(t) in its polyline arc length t
// (not-a-knot ends), and each knot's y is that curve's where x(t) = x_k on
// the knot's side: the loft's curvature is then the outline's, whatever the
// spacing of its points and however finely x is rounded near the leading
// edge (a parameter such as phi = arccos(2 x - 1) turns a rounding of x
// there into a large error in the parameter). A nose ahead of or behind
// x = 0 (between the points) is stretched to x = 0, the trailing edge kept
// at x = 1. Each side must be a graph over x; throws InputError naming
// `field` otherwise.
// x(t) and y(t) through an outline's points at parameters t: the
// interpolating not-a-knot splines, or where a coordinate's values all lie
// on a decimal grid of spacing q >= 1e-9 (a file printing them rounded),
// the smoothing spline for rounding errors of variance q^2 / 12.
// A smooth closed outline (a round root section) with rounded coordinates
// is smoothed as its radius about its centroid instead, then interpolated in
// the smoothed points' polyline arc length (scaled to t's range): `t` holds
// the parameter of each point and `x_at` the curve's x there (otherwise the
// given t and x).
struct OutlineCurve {
  CubicSpline x, y;
  std::vector<double> t, x_at;
};
OutlineCurve OutlineOf(const std::vector<double>& t,
                       const std::vector<double>& x,
                       const std::vector<double>& y);

std::vector<double> AirfoilAtKnots(const AirfoilShape& a, int knots,
                                   const std::string& field);

}  // namespace bladepath
