// The loft's curvature against closed forms on prismatic blades of a circle,
// an ellipse and a NACA 0012 section given at unevenly spaced points (as
// files give them: not at the loft's knots), and the curvature lattice's
// window consistency and convergence on the cambered, tapered test blade.
#include "problems/blade/blade_curvature.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "problems/blade/blade_loft.h"
#include "problems/blade/blade_solid.h"
#include "tests/problems/blade/blade_examples.h"

namespace bladepath {
namespace {

using testing::Curve;
using testing::Loft;
using testing::Prism;

// An outline x = (1 + cos t) / 2, y = b sin t (b = 1/2: the circle of
// diameter 1) at n + 1 unevenly spaced t from 0 to 2 pi.
AirfoilShape Ellipse(double b, int n) {
  AirfoilShape a;
  a.name = "ellipse";
  a.relative_thickness = 2.0 * b;
  for (int i = 0; i <= n; ++i) {
    const double u = double(i) / n;
    const double t = 2.0 * M_PI * (u + 0.03 * std::sin(4.0 * M_PI * u));
    a.x.push_back(0.5 * (1.0 + std::cos(t)));
    a.y.push_back(b * std::sin(t));
  }
  return a;
}

// Largest relative error of the loft's larger principal curvature against
// `exact(phi)` (1/m) over the lattice's side points at span 0.5, and the
// smaller one's largest magnitude (0 on a prism).
struct Errors {
  double relative = 0.0, along = 0.0;
  int samples = 0;
};
template <typename Exact>
Errors Compare(const BladeLoftFace& loft, Exact exact) {
  Errors e;
  for (const LatticePoint& q :
       CurvatureLatticePoints(0.5, 0.5, CurvatureLattice{})) {
    const Eigen::Vector2d k =
        PrincipalCurvatures(loft, loft.SurfacePoint(q.phi, 0.5));
    const double want = exact(q.phi);
    e.relative = std::max(e.relative, std::abs(k[1] - want) / want);
    e.along = std::max(e.along, std::abs(k[0]));
    ++e.samples;
  }
  return e;
}

class AnalyticSectionTest : public ::testing::TestWithParam<int> {};

TEST_P(AnalyticSectionTest, CircleIsOneOverR) {
  // 121 points, not at the knots; chord 2.6 m: R = 1.3 m (IEA-3.4's root).
  const auto loft = Loft(Prism(Ellipse(0.5, 120), 2.6, GetParam()));
  const Errors e = Compare(*loft, [](double) { return 1.0 / 1.3; });
  EXPECT_GE(e.samples, 90);
  EXPECT_LE(e.relative, 0.01);
  EXPECT_LE(e.along, 1e-6);
  const std::vector<SideCurvature> c =
      SideCurvatures(*loft, 0.0, 1.0, CurvatureLattice{});
  for (const SideCurvature& side : c) {
    EXPECT_NEAR(side.max.k, 1.0 / 1.3, 0.01 / 1.3) << side.side;
    EXPECT_NEAR(side.min.k, 0.0, 1e-6) << side.side;
  }
}

TEST_P(AnalyticSectionTest, EllipseMatchesItsClosedForm) {
  // Semi-axes A = c / 2 and B = c b; at parameter t = phi the curvature is
  // A B / (A^2 sin^2 t + B^2 cos^2 t)^1.5, from A / B^2 at the leading edge
  // to B / A^2 at mid-chord.
  const double c = 2.0, A = 0.5 * c, B = 0.25 * c;
  const auto loft = Loft(Prism(Ellipse(0.25, 160), c, GetParam()));
  const Errors e = Compare(*loft, [&](double t) {
    const double st = std::sin(t), ct = std::cos(t);
    return A * B / std::pow(A * A * st * st + B * B * ct * ct, 1.5);
  });
  EXPECT_LE(e.relative, 0.01);
  EXPECT_LE(e.along, 1e-6);
}

TEST_P(AnalyticSectionTest, Naca0012MatchesItsClosedForm) {
  // y_t(x) = 5 t (0.2969 sqrt x - 0.126 x - 0.3516 x^2 + 0.2843 x^3 -
  // 0.1015 x^4) at 91 cosine-spaced x a side; curvature |y''| / (1 +
  // y'^2)^1.5 over the chord. The leading edge (x = 0, where y_t' is
  // infinite) is the circle of radius 1.1019 t^2 chords.
  const double t = 0.12, c = 2.0;
  const auto loft =
      Loft(Prism(testing::Naca("naca0012", 0.0, 0.4, t), c, GetParam()));
  const Errors e = Compare(*loft, [&](double phi) {
    const double x = 0.5 * (1.0 + std::cos(phi));
    if (x < 1e-12) return 1.0 / (1.1019 * t * t * c);
    const double r = std::sqrt(x);
    const double d1 = 5.0 * t *
                      (0.5 * 0.2969 / r - 0.126 - 2.0 * 0.3516 * x +
                       3.0 * 0.2843 * x * x - 4.0 * 0.1015 * x * x * x);
    const double d2 = 5.0 * t *
                      (-0.25 * 0.2969 / (r * x) - 2.0 * 0.3516 +
                       6.0 * 0.2843 * x - 12.0 * 0.1015 * x * x);
    return std::abs(d2) / std::pow(1.0 + d1 * d1, 1.5) / c;
  });
  EXPECT_LE(e.relative, 0.01);
  EXPECT_LE(e.along, 1e-6);
}

// Trailing edges are reported as corners: a circle closes smoothly (its
// sides' secants over phi = h / 8, h = 2 pi / 256, each turn by h / 16 from
// the tangent, so they meet at 180 - 360 / 2048 = 179.82 degrees), NACA
// 0012's blunt edge of 2 y_t(1) = 0.00252 chords meets each side at 90
// degrees plus the side's slope angle there, atan(0.1403) = 7.99 degrees.
TEST_P(AnalyticSectionTest, TrailingEdgesAreCorners) {
  const auto circle = Loft(Prism(Ellipse(0.5, 120), 2.6, GetParam()));
  const TrailingEdgeCorners c =
      TrailingEdgeCornersOf(*circle, 0.2, 0.8, CurvatureLattice{});
  EXPECT_TRUE(c.sharp_somewhere);
  EXPECT_NEAR(c.angle_min, 180.0 - 360.0 / 2048.0, 0.01);
  EXPECT_NEAR(c.angle_max, 180.0 - 360.0 / 2048.0, 0.01);
  EXPECT_LE(c.gap_max, 1e-9);
  const auto naca =
      Loft(Prism(testing::Naca("naca0012", 0.0, 0.4, 0.12), 2.0, GetParam()));
  const TrailingEdgeCorners n =
      TrailingEdgeCornersOf(*naca, 0.2, 0.8, CurvatureLattice{});
  EXPECT_FALSE(n.sharp_somewhere);
  EXPECT_NEAR(n.gap_min, 2.0 * 0.00252, 1e-4);
  EXPECT_NEAR(n.angle_min, 97.99, 0.2);
  EXPECT_NEAR(n.angle_max, 97.99, 0.2);
}

INSTANTIATE_TEST_SUITE_P(WindioVersions, AnalyticSectionTest,
                         ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "windio" + std::to_string(info.param);
                         });

// A sub-window's range lies within its parent's (its samples are a subset),
// in the table's lattice and in describe's (Solid::FaceCurvatureRange), and
// refining the lattice moves the extremes less and less.
TEST(CurvatureLattice, SubWindowWithinParentAndConverges) {
  const auto loft = Loft(testing::NacaBlade());
  const CurvatureLattice lattice;
  const auto parent = SideCurvatures(*loft, 0.25, 0.45, lattice);
  const auto child = SideCurvatures(*loft, 0.39, 0.41, lattice);
  for (int side = 0; side < 2; ++side) {
    EXPECT_GE(child[side].min.k, parent[side].min.k);
    EXPECT_LE(child[side].max.k, parent[side].max.k);
    EXPECT_GE(parent[side].max.s, 0.25);
    EXPECT_LE(parent[side].max.s, 0.45);
  }
  const auto whole = MakeBladeSolid(testing::NacaBlade(), 0.25, 0.45, "a");
  const auto part = MakeBladeSolid(testing::NacaBlade(), 0.39, 0.41, "b");
  const CurvatureRange& kw = whole->FaceCurvatureRange(0);
  const CurvatureRange& kp = part->FaceCurvatureRange(0);
  EXPECT_GT(kp.samples, 0);
  EXPECT_LE(kp.samples, kw.samples);
  EXPECT_GE(kp.k_min, kw.k_min);
  EXPECT_LE(kp.k_max, kw.k_max);

  // Refinement: the leading-edge maximum by 1x, 2x, 4x the points a side.
  double k[3];
  for (int r = 0; r < 3; ++r) {
    CurvatureLattice fine;
    fine.spans_per_unit = 100;
    fine.points_per_side = 48 << r;
    k[r] = SideCurvatures(*loft, 0.3, 0.4, fine)[0].max.k;
  }
  EXPECT_LE(std::abs(k[2] - k[1]), std::abs(k[1] - k[0]) + 1e-9 * k[2]);
  EXPECT_LE(std::abs(k[2] - k[1]), 0.01 * k[2]);
}

}  // namespace
}  // namespace bladepath
