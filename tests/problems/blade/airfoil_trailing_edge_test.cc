// The loft's section curvature against the closed form of NACA 4-digit
// airfoils (0012 and the cambered 2412) with open (blunt) and closed (sharp)
// trailing edges, at full precision and with coordinates rounded as windIO
// files print them, over x_c in [0.02, 0.95] on both sides; and the
// trailing edge reported as a corner whose sides meet it with their own
// tangents (no fillet).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "problems/blade/blade_curvature.h"
#include "problems/blade/blade_loft.h"
#include "tests/problems/blade/blade_examples.h"

namespace bladepath {
namespace {

using testing::Loft;
using testing::Prism;

// NACA 4-digit with the thickness added normal to the chord line, so each
// side is a graph y(x) with a closed-form curvature: thickness t, camber m at
// p, a4 = -0.1015 (open trailing edge, 0.00252 chords thick at t = 0.12) or
// -0.1036 (closed).
struct Naca4 {
  double m = 0.0, p = 0.4, t = 0.12, a4 = -0.1015;

  // y and its first two x derivatives on a side (+1 suction, -1 pressure).
  Eigen::Vector3d Side(double x, double sign) const {
    const double r = std::sqrt(x);
    const double yt = 5.0 * t *
                      (0.2969 * r - 0.1260 * x - 0.3516 * x * x +
                       0.2843 * x * x * x + a4 * x * x * x * x);
    const double yt1 = 5.0 * t *
                       (0.5 * 0.2969 / r - 0.1260 - 2.0 * 0.3516 * x +
                        3.0 * 0.2843 * x * x + 4.0 * a4 * x * x * x);
    const double yt2 = 5.0 * t *
                       (-0.25 * 0.2969 / (r * x) - 2.0 * 0.3516 +
                        6.0 * 0.2843 * x + 12.0 * a4 * x * x);
    double yc = 0.0, yc1 = 0.0, yc2 = 0.0;
    if (m > 0.0) {
      const double q = x < p ? p * p : (1.0 - p) * (1.0 - p);
      yc = x < p ? m / q * (2.0 * p * x - x * x)
                 : m / q * ((1.0 - 2.0 * p) + 2.0 * p * x - x * x);
      yc1 = m / q * (2.0 * p - 2.0 * x);
      yc2 = -2.0 * m / q;
    }
    return {yc + sign * yt, yc1 + sign * yt1, yc2 + sign * yt2};
  }
  // Signed curvature per chord, convex positive (outward normal up on the
  // suction side, down on the pressure side).
  double Curvature(double x, double sign) const {
    const Eigen::Vector3d y = Side(x, sign);
    return -sign * y[2] / std::pow(1.0 + y[1] * y[1], 1.5);
  }
  // 91 cosine-spaced points a side, trailing edge over the suction side to
  // the leading edge and back; rounded to `decimals` unless negative.
  AirfoilShape Outline(int decimals) const {
    AirfoilShape a;
    a.name = "naca";
    a.relative_thickness = t;
    const double scale = std::pow(10.0, decimals);
    auto round = [&](double v) {
      return decimals < 0 ? v : std::round(v * scale) / scale;
    };
    const int n = 90;
    for (int i = 0; i <= n; ++i) {
      const double x = 0.5 * (1.0 + std::cos(M_PI * i / n));
      a.x.push_back(round(x));
      a.y.push_back(round(Side(x, 1.0)[0]));
    }
    for (int i = n - 1; i >= 0; --i) {
      const double x = 0.5 * (1.0 + std::cos(M_PI * i / n));
      a.x.push_back(round(x));
      a.y.push_back(round(Side(x, -1.0)[0]));
    }
    return a;
  }
};

constexpr double kChord = 2.0;
constexpr double kCamberBand = 0.08;

// Worst errors of the prism's section curvature (the principal curvature
// of larger magnitude; the other is the straight span's, 0) over 400 points
// a side with x_c in [x0, x1]: relative to the closed form, and in units of
// the rounding's own curvature noise q / dx^2 (dx = (pi / 90) sqrt(x (1 -
// x)), the points' local spacing in x; q = 10^-decimals). A cambered
// section leaves out |x_c - p| < kCamberBand: there the closed form's camber
// line y_c is only C1 (y_c'' jumps from -2m/p^2 to -2m/(1-p)^2, 46 % of
// 2412's curvature at p), which no C2 spline follows.
struct Worst {
  double relative = 0.0, noise = 0.0, x_c = 0.0;
};
Worst Compare(const Naca4& naca, int decimals, int major, double x0,
              double x1) {
  const auto loft = Loft(Prism(naca.Outline(decimals), kChord, major));
  const double q = decimals < 0 ? 0.0 : std::pow(10.0, -decimals);
  Worst w;
  for (int side = 0; side < 2; ++side) {
    for (int i = 0; i <= 400; ++i) {
      const double x = x0 + (x1 - x0) * i / 400.0;
      if (naca.m > 0.0 && std::abs(x - naca.p) < kCamberBand) continue;
      const double a = std::acos(2.0 * x - 1.0);
      const double phi = side == 0 ? a : 2.0 * M_PI - a;
      const Eigen::Vector2d k =
          PrincipalCurvatures(*loft, loft->SurfacePoint(phi, 0.5));
      const double got = k[0] + k[1];
      const double want = naca.Curvature(x, side == 0 ? 1.0 : -1.0) / kChord;
      const double e = std::abs(got / want - 1.0);
      if (e > w.relative) w.relative = e, w.x_c = x;
      if (q > 0.0) {
        const double dx = M_PI / 90.0 * std::sqrt(x * (1.0 - x));
        w.noise =
            std::max(w.noise, std::abs(got - want) * kChord / (q / (dx * dx)));
      }
    }
  }
  return w;
}

struct Case {
  const char* name;
  Naca4 naca;
};
const Case kCases[] = {
    {"0012 open", {0.0, 0.4, 0.12, -0.1015}},
    {"0012 closed", {0.0, 0.4, 0.12, -0.1036}},
    {"2412 open", {0.02, 0.4, 0.12, -0.1015}},
    {"2412 closed", {0.02, 0.4, 0.12, -0.1036}},
};

// At full precision the loft's curvature is the closed form's to 1 % over
// x_c in [0.02, 0.95] and on to 0.99, next to the trailing-edge corner, on
// both sides, for both windIO versions' paths (chord-wise knots, arc-length
// blend).
TEST(NacaCurvature, FullPrecisionWithinOnePercentToTheTrailingEdge) {
  for (const Case& c : kCases) {
    for (int major : {1, 2}) {
      const Worst body = Compare(c.naca, -1, major, 0.02, 0.95);
      const Worst aft = Compare(c.naca, -1, major, 0.95, 0.99);
      std::printf(
          "%s windIO %d: worst %.3f %% (x_c %.3f), aft %.3f %% (x_c "
          "%.3f)\n",
          c.name, major, 100.0 * body.relative, body.x_c, 100.0 * aft.relative,
          aft.x_c);
      EXPECT_LE(body.relative, 0.01) << c.name << " windIO " << major;
      EXPECT_LE(aft.relative, 0.01) << c.name << " windIO " << major;
    }
  }
}

// With coordinates rounded to q = 10^-d the outline's points carry a
// curvature noise of order q / dx^2 (0.017, 0.17 and 1.7 per chord at x_c
// 0.95 for d = 6, 5, 4, against NACA's 0.15 per chord there): no spline
// through or near the points can tell it from the shape. The loft adds no
// error beyond it: its worst error stays within 5 q / dx^2 on every side and
// case. A closed edge stays one point under the smoothing (its sides
// would otherwise cross there by up to the rounding).
TEST(NacaCurvature, RoundedErrorIsTheRoundingsNoise) {
  for (const Case& c : kCases) {
    for (int decimals : {6, 5, 4}) {
      for (int major : {1, 2}) {
        const Worst w = Compare(c.naca, decimals, major, 0.02, 0.95);
        std::printf(
            "%s, %d decimals, windIO %d: worst %.3g %% (x_c %.3f), "
            "%.2f q/dx^2\n",
            c.name, decimals, major, 100.0 * w.relative, w.x_c, w.noise);
        EXPECT_LE(w.noise, 5.0) << c.name << ", " << decimals << " decimals";
      }
    }
  }
}

// Each side meets its trailing-edge corner along its own tangent (no fillet
// towards the closing segment): a blunt edge's interior angles are 90
// degrees plus the side's slope angle, atan |y'(1)|, and a sharp edge's is
// the angle between the sides' slopes (2 atan 0.1451 = 16.51 degrees for the
// closed NACA 0012).
TEST(NacaCurvature, TrailingEdgeIsACornerOfTheSidesTangents) {
  for (const Case& c : kCases) {
    const auto loft = Loft(Prism(c.naca.Outline(-1), kChord));
    const TrailingEdgeCorners te =
        TrailingEdgeCornersOf(*loft, 0.2, 0.8, CurvatureLattice{});
    const double ss = std::atan(std::abs(c.naca.Side(1.0, 1.0)[1]));
    const double ps = std::atan(std::abs(c.naca.Side(1.0, -1.0)[1]));
    const double deg = 180.0 / M_PI;
    if (c.naca.a4 > -0.102) {
      EXPECT_FALSE(te.sharp_somewhere) << c.name;
      EXPECT_NEAR(te.angle_min, 90.0 + deg * std::min(ss, ps), 0.05) << c.name;
      EXPECT_NEAR(te.angle_max, 90.0 + deg * std::max(ss, ps), 0.05) << c.name;
    } else {
      EXPECT_TRUE(te.sharp_somewhere) << c.name;
      EXPECT_LE(te.gap_max, 1e-12) << c.name;
      // The camber turns both slopes alike, so the angle is their difference.
      const double sharp = deg * std::abs(std::atan(c.naca.Side(1.0, 1.0)[1]) -
                                          std::atan(c.naca.Side(1.0, -1.0)[1]));
      EXPECT_NEAR(te.angle_min, sharp, 0.05) << c.name;
      EXPECT_NEAR(te.angle_max, sharp, 0.05) << c.name;
    }
  }
}

}  // namespace
}  // namespace bladepath
