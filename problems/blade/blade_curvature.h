#pragma once

#include <string>
#include <vector>

#include "problems/blade/blade_loft.h"

namespace bladepath {

// Curvature of the lofted blade read on one fixed lattice of surface
// coordinates (docs/blades.md, "Curvature"), so that a window's range is
// taken over a subset of its parent window's samples and lies inside it,
// and refining the lattice only adds samples.
struct CurvatureLattice {
  int spans_per_unit = 500;  // span stations s = j / spans_per_unit
  int points_per_side = 48;  // phi = pi (1 -+ i / points_per_side)
  // Chord fraction next to the trailing edge left out of the sides: there
  // the side meets the trailing edge in a corner (reported as a corner).
  double te_band = 0.01;
};

// The lattice points (s, phi) of the sides with s in [s0, s1], leading edge
// included on both sides, trailing-edge band left out; side 0 suction.
struct LatticePoint {
  double s = 0.0, phi = 0.0;
  int side = 0;
};
std::vector<LatticePoint> CurvatureLatticePoints(double s0, double s1,
                                                 const CurvatureLattice& l);

// One extreme principal curvature and where it lies.
struct CurvatureExtreme {
  double k = 0.0;             // 1/m
  double s = 0.0, x_c = 0.0;  // span, chord fraction from the leading edge
  std::string side;           // suction or pressure
};
struct SideCurvature {
  std::string side;
  CurvatureExtreme min, max;
  int samples = 0;
};
// Per side (suction, then pressure) over s in [s0, s1].
std::vector<SideCurvature> SideCurvatures(const BladeLoftFace& loft, double s0,
                                          double s1,
                                          const CurvatureLattice& lattice);

// The trailing edge over s in [s0, s1] on the lattice's stations: its gap
// (m) and the interior angle (degrees) at each of its corners: between the
// side's direction from it (its secant over an eighth of the first knot
// interval, the side's tangent to O(phi^2)) and the trailing-edge segment
// if blunt, between the sides if sharp (gap below 1e-3 chords; a section
// that closes smoothly reads 180 - 360 / 2048 = 179.82). Curvature is
// undefined there.
struct TrailingEdgeCorners {
  double gap_min = 0.0, gap_max = 0.0;
  double angle_min = 0.0, angle_max = 0.0;  // over both corners
  double s_angle_min = 0.0;                 // span of the sharpest corner
  bool sharp_somewhere = false;
  int stations = 0;
};
TrailingEdgeCorners TrailingEdgeCornersOf(const BladeLoftFace& loft, double s0,
                                          double s1,
                                          const CurvatureLattice& lattice);

// The surface coordinates of a point on the loft: span, chord fraction and
// side of its in-plane nearest point.
CurvatureExtreme SurfaceCoordinatesOf(const BladeLoftFace& loft, const Vec3& p);

}  // namespace bladepath
