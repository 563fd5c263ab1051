#pragma once
// The example blades of the blade tests: a blade of circles (a cylinder, so
// with closed forms) and a twisted, prebent 20 m blade of NACA-like
// sections (and that blade read as windIO 2.x, its sections then normal to a
// curved reference axis), built in code so that no windIO file is needed.

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "problems/blade/blade_loft.h"
#include "problems/blade/blade_shape.h"
#include "problems/blade/blade_surface.h"

namespace bladepath::testing {

inline constexpr double kTwoPi = 2.0 * M_PI;

inline SpanCurve Curve(std::vector<double> grid, std::vector<double> values) {
  return SpanCurve{std::move(grid), std::move(values)};
}

// A circle of diameter 1 through (1, 0) and (0, 0), at phi = 2 pi i / (2K):
// the knots and the midpoints between them.
inline AirfoilShape Circle() {
  AirfoilShape a;
  a.name = "circle";
  a.relative_thickness = 1.0;
  const int n = 2 * BladeSurface::kKnots;
  for (int i = 0; i <= n; ++i) {
    const double phi = kTwoPi * i / n;
    a.x.push_back(0.5 * (1.0 + std::cos(phi)));
    a.y.push_back(0.5 * std::sin(phi));
  }
  return a;
}

// A blade of circles of radius R (a cylinder about the z axis from z = 0 to
// `length`), twisted by a constant angle, which changes nothing.
inline BladeOuterShape CircleBlade(double radius, double length) {
  BladeOuterShape b;
  b.airfoils = {Circle()};
  b.airfoil_span = {0.0, 1.0};
  b.airfoil_names = {"circle", "circle"};
  b.chord = Curve({0.0, 1.0}, {2.0 * radius, 2.0 * radius});
  b.twist = Curve({0.0, 1.0}, {0.3, 0.3});
  b.pitch_axis = Curve({0.0, 1.0}, {0.5, 0.5});
  b.ref_x = Curve({0.0, 1.0}, {0.0, 0.0});
  b.ref_y = Curve({0.0, 1.0}, {0.0, 0.0});
  b.ref_z = Curve({0.0, 1.0}, {0.0, length});
  return b;
}

// NACA 4-digit-like section (thickness added normal to the chord, so x is
// monotone on each side) with its open, blunt trailing edge.
inline AirfoilShape Naca(const std::string& name, double m, double p,
                         double t) {
  AirfoilShape a;
  a.name = name;
  a.relative_thickness = t;
  const int n = 90;
  auto side = [&](double x, double sign) {
    const double yt = 5.0 * t *
                      (0.2969 * std::sqrt(x) - 0.1260 * x - 0.3516 * x * x +
                       0.2843 * x * x * x - 0.1015 * x * x * x * x);
    const double yc =
        x < p ? m / (p * p) * (2 * p * x - x * x)
              : m / ((1 - p) * (1 - p)) * ((1 - 2 * p) + 2 * p * x - x * x);
    return yc + sign * yt;
  };
  for (int i = 0; i <= n; ++i) {  // suction: trailing edge to leading edge
    const double x = 0.5 * (1.0 + std::cos(M_PI * i / n));
    a.x.push_back(x);
    a.y.push_back(side(x, 1.0));
  }
  for (int i = n - 1; i >= 0; --i) {  // pressure: back to the trailing edge
    const double x = 0.5 * (1.0 + std::cos(M_PI * i / n));
    a.x.push_back(x);
    a.y.push_back(side(x, -1.0));
  }
  return a;
}

// A 20 m blade: chord 3 to 1 m, twist 0.25 to -0.03 rad, prebend and sweep,
// three airfoils blended by relative thickness.
inline BladeOuterShape NacaBlade() {
  BladeOuterShape b;
  b.airfoils = {Naca("naca4430", 0.04, 0.4, 0.30),
                Naca("naca4418", 0.04, 0.4, 0.18),
                Naca("naca2412", 0.02, 0.4, 0.12)};
  b.airfoil_span = {0.0, 0.4, 1.0};
  b.airfoil_names = {"naca4430", "naca4418", "naca2412"};
  b.chord = Curve({0.0, 0.3, 1.0}, {2.5, 3.0, 1.0});
  b.twist = Curve({0.0, 0.5, 1.0}, {0.25, 0.05, -0.03});
  b.pitch_axis = Curve({0.0, 1.0}, {0.35, 0.3});
  b.ref_x = Curve({0.0, 0.5, 1.0}, {0.0, -0.1, -0.5});
  b.ref_y = Curve({0.0, 1.0}, {0.0, 0.1});
  b.ref_z = Curve({0.0, 1.0}, {0.0, 20.0});
  return b;
}

// The same blade as windIO 2.x gives it, with a reference axis curved in x
// and in y (up to 16 degrees of tilt): its sections lie normal to the axis.
inline BladeOuterShape TiltedNacaBlade() {
  BladeOuterShape b = NacaBlade();
  b.windio_major = 2;
  b.ref_x = Curve({0.0, 0.4, 0.7, 1.0}, {0.0, -0.3, -0.9, -2.2});
  b.ref_y = Curve({0.0, 0.5, 1.0}, {0.0, 0.2, 0.9});
  return b;
}

inline std::shared_ptr<const BladeLoftFace> Loft(const BladeOuterShape& b) {
  return std::make_shared<BladeLoftFace>(
      "loft", std::make_shared<const BladeSurface>(b, "blade"));
}

// A straight, untwisted prism of one airfoil: its sections' curvature is the
// airfoil's over the chord, and the span direction is straight.
inline BladeOuterShape Prism(const AirfoilShape& a, double chord,
                             int major = 1) {
  BladeOuterShape b;
  b.windio_major = major;
  b.airfoils = {a};
  b.airfoil_span = {0.0, 1.0};
  b.airfoil_names = {a.name, a.name};
  b.chord = Curve({0.0, 1.0}, {chord, chord});
  b.twist = Curve({0.0, 1.0}, {0.0, 0.0});
  b.pitch_axis = Curve({0.0, 1.0}, {0.5, 0.5});
  b.ref_x = Curve({0.0, 1.0}, {0.0, 0.0});
  b.ref_y = Curve({0.0, 1.0}, {0.0, 0.0});
  b.ref_z = Curve({0.0, 1.0}, {0.0, 6.0});
  return b;
}

}  // namespace bladepath::testing
