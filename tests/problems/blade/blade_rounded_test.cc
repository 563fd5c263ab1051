// The loft's curvature on sections whose coordinates are printed rounded, as
// the reference blades print theirs: a circle and an ellipse at IEA-3.4's
// spacing and rounding (361 points, four decimals) and IEA-15's (101
// points, five), NACA 0012 at five decimals, and the circular root sections
// of the two reference blades themselves, against 1/R and the closed forms.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "problems/blade/airfoil_knots.h"
#include "problems/blade/blade_curvature.h"
#include "problems/blade/blade_interp.h"
#include "problems/blade/blade_loft.h"
#include "problems/blade/windio.h"
#include "tests/problems/blade/blade_examples.h"
#include "tests/test_paths.h"

namespace bladepath {
namespace {

using testing::Curve;
using testing::Loft;
using testing::Prism;

double Round(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

// x = (1 + cos t) / 2, y = b sin t at n + 1 even steps of t (b = 1/2: the
// circle of diameter 1), rounded to `decimals`.
AirfoilShape RoundedEllipse(double b, int n, int decimals) {
  AirfoilShape a;
  a.name = "ellipse";
  a.relative_thickness = 2.0 * b;
  for (int i = 0; i <= n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    a.x.push_back(Round(0.5 * (1.0 + std::cos(t)), decimals));
    a.y.push_back(Round(b * std::sin(t), decimals));
  }
  return a;
}

// The largest relative error of the loft's larger principal curvature
// against exact(phi) (1/m) over the curvature lattice's side points at span
// 0.5 (leading edge included, the last 1 % of the chord left out).
template <typename Exact>
double WorstRelative(const AirfoilShape& a, double chord, Exact exact) {
  const auto loft = Loft(Prism(a, chord));
  double worst = 0.0;
  int samples = 0;
  for (const LatticePoint& q :
       CurvatureLatticePoints(0.5, 0.5, CurvatureLattice{})) {
    const Eigen::Vector2d k =
        PrincipalCurvatures(*loft, loft->SurfacePoint(q.phi, 0.5));
    worst = std::max(worst, std::abs(k[1] / exact(q.phi) - 1.0));
    ++samples;
  }
  EXPECT_GE(samples, 90);
  return worst;
}

// The ellipse's curvature at parameter t = phi, chord c (semi-axes c / 2 and
// c b): A B / (A^2 sin^2 t + B^2 cos^2 t)^1.5.
double EllipseCurvature(double b, double c, double t) {
  const double A = 0.5 * c, B = b * c;
  const double st = std::sin(t), ct = std::cos(t);
  return A * B / std::pow(A * A * st * st + B * B * ct * ct, 1.5);
}

TEST(RoundedSectionTest, CircleIsOneOverRWithinOnePercent) {
  // R = 1.3 m, IEA-3.4's root; and five decimals at 101 points (IEA-15's).
  for (const auto& [n, decimals] : {std::pair{360, 4}, std::pair{100, 5}}) {
    const double worst = WorstRelative(RoundedEllipse(0.5, n, decimals), 2.6,
                                       [](double) { return 1.0 / 1.3; });
    EXPECT_LE(worst, 0.01) << n << " points, " << decimals << " decimals";
  }
}

TEST(RoundedSectionTest, EllipseMatchesItsClosedFormWithinOnePercent) {
  // Slightly and clearly oval roots: thickness 90 % and 70 % of the chord.
  for (double b : {0.45, 0.35}) {
    for (const auto& [n, decimals] : {std::pair{360, 4}, std::pair{100, 5}}) {
      const double worst =
          WorstRelative(RoundedEllipse(b, n, decimals), 2.6,
                        [&](double t) { return EllipseCurvature(b, 2.6, t); });
      EXPECT_LE(worst, 0.01)
          << "b " << b << ", " << n << " points, " << decimals << " decimals";
    }
  }
}

// The circular root sections of the reference blades (Apache-2.0, files in
// problems/blades/windio/; see the README there): IEA-3.4's `cylinder`
// (four decimals, 361 points), IEA-15's `circular` (five, 101).
TEST(RoundedSectionTest, ReferenceBladeRootsAreCircles) {
  const std::pair<const char*, const char*> roots[] = {
      {"IEA-3.4-130-RWT.windIO1.yaml", "cylinder"},
      {"IEA-15-240-RWT.windIO1.yaml", "circular"},
      {"IEA-15-240-RWT.windIO2.yaml", "circular"}};
  for (const auto& [file, section] : roots) {
    const BladeOuterShape blade = ReadWindioBlade(
        std::string(BLADEPATH_SOURCE_DIR) + "/problems/blades/windio/" + file);
    // C++17 lambdas cannot capture a structured binding.
    const std::string name = section;
    const auto it =
        std::find_if(blade.airfoils.begin(), blade.airfoils.end(),
                     [&](const AirfoilShape& a) { return a.name == name; });
    ASSERT_NE(it, blade.airfoils.end()) << file;
    const double worst =
        WorstRelative(*it, 2.6, [](double) { return 1.0 / 1.3; });
    EXPECT_LE(worst, 0.01) << file;
  }
}

// The smoothing moves each point of a round section along its ray from the
// centroid by no more than its rounding box reaches along it: within
// hypot(q / 2, q / 2) of the printed point, and the outline stays closed.
TEST(RoundedSectionTest, SmoothingStaysWithinTheRounding) {
  for (const auto& [n, decimals] : {std::pair{360, 4}, std::pair{100, 5}}) {
    const AirfoilShape a = RoundedEllipse(0.35, n, decimals);
    std::vector<double> t = {0.0};
    for (size_t i = 1; i < a.x.size(); ++i) {
      t.push_back(t.back() +
                  std::hypot(a.x[i] - a.x[i - 1], a.y[i] - a.y[i - 1]));
    }
    const OutlineCurve c = OutlineOf(t, a.x, a.y);
    ASSERT_EQ(c.t.size(), t.size());
    const double reach = std::hypot(0.5, 0.5) * std::pow(10.0, -decimals);
    double moved = 0.0;
    for (size_t i = 0; i < t.size(); ++i) {
      const double d = std::hypot(c.x(c.t[i]) - a.x[i], c.y(c.t[i]) - a.y[i]);
      EXPECT_LE(d, reach * (1.0 + 1e-9)) << i;
      moved = std::max(moved, d);
    }
    EXPECT_GT(moved, 0.0);  // smoothed, not interpolated
    EXPECT_EQ(c.x(c.t.front()), c.x(c.t.back()));
    EXPECT_EQ(c.y(c.t.front()), c.y(c.t.back()));
  }
}

// Per-point bounds: every residual within its own bound and one of them at
// it (the smoothest spline within them); equal bounds give the scalar
// bound's spline to the bit; a zero bound interpolates.
TEST(RoundedSectionTest, SmoothingSplineKeepsEachBound) {
  std::vector<double> x, y, bounds;
  for (int i = 0; i <= 60; ++i) {
    x.push_back(0.1 * i);
    y.push_back(Round(std::sin(0.1 * i), 3));
    bounds.push_back(i % 3 == 0 ? 2e-4 : 5e-4);
  }
  const CubicSpline s = CubicSpline::Smoothing(x, y, bounds);
  double tightest = 0.0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double r = std::abs(s(x[i]) - y[i]);
    EXPECT_LE(r, bounds[i] * (1.0 + 1e-12)) << i;
    tightest = std::max(tightest, r / bounds[i]);
  }
  EXPECT_GT(tightest, 0.999);
  const CubicSpline a = CubicSpline::Smoothing(x, y, 5e-4);
  const CubicSpline b =
      CubicSpline::Smoothing(x, y, std::vector<double>(x.size(), 5e-4));
  for (double t = 0.0; t <= 6.0; t += 0.013) EXPECT_EQ(a(t), b(t)) << t;
  bounds[7] = 0.0;
  const CubicSpline c = CubicSpline::Smoothing(x, y, bounds);
  for (size_t i = 0; i < x.size(); ++i) EXPECT_EQ(c(x[i]), y[i]) << i;
}

}  // namespace
}  // namespace bladepath
