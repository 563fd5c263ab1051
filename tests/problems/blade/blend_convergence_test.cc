// A windIO 2.x blade whose sections blend a circle into NACA 4-digit
// sections (closed forms, no shared data), one of them drawn as files such
// as IEA-15's SNL-FFA-W3-500 draw a blunt trailing edge: through a point at
// x = 1, its corners at x < 1. The blended sections' curvature converges as
// the lattice is refined, up to the trailing-edge band.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "problems/blade/airfoil_closing_segment.h"
#include "problems/blade/blade_curvature.h"
#include "problems/blade/windio_airfoil.h"
#include "tests/problems/blade/blade_examples.h"

namespace bladepath {
namespace {

using testing::Curve;
using testing::Naca;

// NACA section with its x scaled so that its trailing-edge corners lie at
// x = `corner`, the closing segment drawn through (1, camber there).
AirfoilShape DrawnTrailingEdge(const AirfoilShape& naca, double corner) {
  AirfoilShape a = naca;
  for (double& x : a.x) x *= corner;
  const double mid = 0.5 * (a.y.front() + a.y.back());
  a.x.insert(a.x.begin(), 1.0);
  a.y.insert(a.y.begin(), mid);
  a.x.push_back(1.0);
  a.y.push_back(mid);
  return a;
}

// The root circle into a drawn 35 % section at s = 0.5 and a 25 % one at
// the tip (NACA m4xx with camber m), read as the windIO reader reads
// airfoils.
BladeOuterShape CircleToNacaBlade(double m) {
  BladeOuterShape b;
  b.windio_major = 2;
  b.airfoils = {testing::Circle(),
                DrawnTrailingEdge(Naca("naca35", m, 0.4, 0.35), 0.9994),
                Naca("naca25", m, 0.4, 0.25)};
  for (AirfoilShape& a : b.airfoils) CheckAndOrientAirfoil(a, a.name);
  b.airfoil_span = {0.0, 0.5, 1.0};
  b.airfoil_names = {"circle", "naca35", "naca25"};
  b.chord = Curve({0.0, 0.5, 1.0}, {4.0, 5.0, 3.0});
  b.twist = Curve({0.0, 1.0}, {0.2, 0.0});
  b.pitch_axis = Curve({0.0, 0.5, 1.0}, {0.5, 0.35, 0.3});
  b.ref_x = Curve({0.0, 1.0}, {0.0, -0.4});
  b.ref_y = Curve({0.0, 1.0}, {0.0, 0.2});
  b.ref_z = Curve({0.0, 1.0}, {0.0, 30.0});
  return b;
}

TEST(DrawnTrailingEdge, OpensToTheCornersAtXOne) {
  const AirfoilShape naca = Naca("n", 0.04, 0.4, 0.35);
  AirfoilShape drawn = DrawnTrailingEdge(naca, 0.9994);
  ASSERT_TRUE(OpenDrawnTrailingEdge(drawn));
  ASSERT_EQ(drawn.x.size(), naca.x.size());
  for (size_t i = 0; i < naca.x.size(); ++i) {
    EXPECT_NEAR(drawn.x[i], naca.x[i], 1e-15) << i;
    EXPECT_EQ(drawn.y[i], naca.y[i]) << i;
  }
  // A circle, a sharp edge closed at one point and an open blunt edge stay.
  AirfoilShape circle = testing::Circle();
  EXPECT_FALSE(OpenDrawnTrailingEdge(circle));
  // Sharp: each side sheared by -x y(1) to meet at (1, 0).
  AirfoilShape sharp = Naca("s", 0.04, 0.4, 0.35);
  const double ys = sharp.y.front(), yp = sharp.y.back();
  const size_t le = sharp.x.size() / 2;
  for (size_t i = 0; i < sharp.x.size(); ++i) {
    sharp.y[i] -= sharp.x[i] * (i <= le ? ys : yp);
  }
  ASSERT_EQ(sharp.x.front(), sharp.x.back());
  ASSERT_EQ(sharp.y.front(), sharp.y.back());
  EXPECT_FALSE(OpenDrawnTrailingEdge(sharp));
  AirfoilShape open = naca;
  EXPECT_FALSE(OpenDrawnTrailingEdge(open));
}

// Each side's k_min and k_max over the circle-to-35 % blends (s 0.1 to
// 0.45) with 48, 96, 192 and 384 points a side: the last doubling moves
// them by under 1 % of the window's curvature scale, and no more than the
// one before (plus that 1 %). With point-wise PCHIP across thickness and
// the drawn edge kept (WISDEM's blend, airfoils as given), the symmetric
// blade's k_min ran -0.088, -0.218, -0.218, -0.233 1/m (at x_c 0.80-0.82), and
// the cambered blade did not load (a fold of 1.6e-4 chord at s = 0.12).
class BlendConvergence : public ::testing::TestWithParam<double> {};

TEST_P(BlendConvergence, CircleToNacaRangesConverge) {
  const auto loft = testing::Loft(CircleToNacaBlade(GetParam()));
  std::vector<std::vector<SideCurvature>> runs;
  for (int r = 0; r < 4; ++r) {
    CurvatureLattice l;
    l.spans_per_unit = 100;
    l.points_per_side = 48 << r;
    runs.push_back(SideCurvatures(*loft, 0.1, 0.45, l));
  }
  double scale = 0.0;
  for (const SideCurvature& c : runs.back()) {
    scale = std::max({scale, std::abs(c.min.k), std::abs(c.max.k)});
  }
  ASSERT_GT(scale, 0.1);
  const double tol = 0.01 * scale;
  for (int side = 0; side < 2; ++side) {
    for (int r = 0; r < 4; ++r) {
      const SideCurvature& c = runs[r][side];
      std::printf(
          "%s x%d: k %.4f (s %.3f x_c %.4f) .. %.4f (s %.3f x_c %.4f)\n",
          c.side.c_str(), 1 << r, c.min.k, c.min.s, c.min.x_c, c.max.k, c.max.s,
          c.max.x_c);
    }
    auto step = [&](int r, bool max) {
      const SideCurvature &a = runs[r][side], &b = runs[r - 1][side];
      return std::abs(max ? a.max.k - b.max.k : a.min.k - b.min.k);
    };
    for (bool max : {false, true}) {
      EXPECT_LE(step(3, max), tol) << side << (max ? " max" : " min");
      EXPECT_LE(step(3, max), step(2, max) + tol) << side;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Camber, BlendConvergence, ::testing::Values(0.0, 0.04),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return info.param == 0.0 ? "naca00" : "naca44";
                         });

}  // namespace
}  // namespace bladepath
