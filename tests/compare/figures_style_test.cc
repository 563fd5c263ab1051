// The figures' logic that a reader relies on: the solver colour table, the
// legend's overlap and infeasible marks (from the shared metrics), and the
// unwrapped blade coordinates and curvature map on the blade of circles (a
// cylinder: u = R phi, curvature 1/R).
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "compare/figure_style.h"
#include "compare/figure_unwrap.h"
#include "problems/blade/blade_solid.h"
#include "problems/metrics.h"
#include "problems/solid.h"
#include "tests/problems/blade/blade_examples.h"

namespace bladepath::compare {
namespace {

using bladepath::testing::kTwoPi;

TEST(SolverColourTest, FixedDistinctAndByBaseSolver) {
  // The colours the committed figures and docs/figures.md show.
  EXPECT_EQ(SolverColour("ipopt"), "#0072b2");
  EXPECT_EQ(SolverColour("ceres"), "#d55e00");
  EXPECT_EQ(SolverColour("nn_sa"), "#009e73");
  // A suite variant not in the table takes its solver's colour.
  EXPECT_EQ(SolverColour("ipopt-tight"), SolverColour("ipopt"));
  EXPECT_EQ(SolverColour("no-such-solver"), "#000000");
  std::set<std::string> seen;
  for (const char* label :
       {"ipopt", "ipopt-alone", "ceres", "ceres-alone", "nn_sa", "nn_sa-quick",
        "nn_sa-rk4-step0.05", "ceres_energy", "straight", "straight-capped"}) {
    EXPECT_TRUE(seen.insert(SolverColour(label)).second) << label;
  }
}

TEST(SolverColourTest, DrawingOrderFollowsTheTable) {
  const Path p = Path::Zero(2, 3);
  const std::vector<PathInput> in = {
      {"mine", p}, {"ceres", p}, {"nn_sa", p}, {"ipopt", p}, {"other", p}};
  std::vector<std::string> labels;
  for (const PathInput& q : InDrawingOrder(in)) labels.push_back(q.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"ipopt", "ceres", "nn_sa", "mine",
                                              "other"}));
}

// Waypoints on the cylinder of radius R = 1 at angles t, pushed out by dr.
Path Arc(double dr, int n) {
  Path p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double t = 0.8 * M_PI * i / (n - 1);
    p.row(i) << (1.0 + dr) * std::cos(t), (1.0 + dr) * std::sin(t),
        0.5 + 1.0 * i / (n - 1);
  }
  return p;
}

TEST(PathStyleTest, OverlapAndInfeasibleFromWaypoints) {
  const auto solid = MakeSolid(
      {{"type", "cylinder"}, {"radius", 1.0}, {"z_min", 0.0}, {"z_max", 2.0}});
  const int n = 9;
  // The chord from the first to the last point of the arc: its middle
  // waypoint is cos(0.4 pi) from the axis, so 1 - cos(0.4 pi) deep.
  Path chord(n, 3);
  const Path arc = Arc(0.0, n);
  for (int i = 0; i < n; ++i) {
    const double a = double(i) / (n - 1);
    chord.row(i) = (1 - a) * arc.row(0) + a * arc.row(n - 1);
  }
  const std::vector<PathStyle> s =
      StylePaths(*solid, {{"ipopt", arc},
                          {"ceres", Arc(2e-4, n)},
                          {"nn_sa", chord},
                          {"straight", Arc(5e-3, n)}});
  ASSERT_EQ(s.size(), 4u);
  EXPECT_FALSE(s[0].infeasible);
  EXPECT_EQ(s[0].overlaps, -1);
  EXPECT_EQ(s[0].legend, "ipopt");
  // 0.2 mm outside: drawn under ipopt, and the legend says how far apart.
  EXPECT_FALSE(s[1].infeasible);
  EXPECT_EQ(s[1].overlaps, 0);
  EXPECT_NEAR(s[1].overlap_distance, 2e-4, 1e-12);
  EXPECT_EQ(s[1].legend, "ceres (under ipopt, max 0.2 mm apart)");
  EXPECT_GT(s[0].line_width, s[1].line_width);
  // Through the solid: dashed, its depth in the legend.
  EXPECT_TRUE(s[2].infeasible);
  EXPECT_NEAR(s[2].max_penetration, 1.0 - std::cos(0.4 * M_PI), 1e-9);
  EXPECT_EQ(s[2].legend, "nn_sa INFEASIBLE, 0.69 m deep");
  // 5 mm away is a path of its own.
  EXPECT_EQ(s[3].overlaps, -1);
  EXPECT_EQ(s[3].legend, "straight");
}

TEST(PathStyleTest, InfeasibleOnlyAboveTheSharedTolerance) {
  const auto solid = MakeSolid(
      {{"type", "cylinder"}, {"radius", 1.0}, {"z_min", 0.0}, {"z_max", 2.0}});
  const std::vector<PathStyle> s =
      StylePaths(*solid, {{"a", Arc(-0.5 * kFeasibilityTolerance, 5)},
                          {"b", Arc(-2.0 * kFeasibilityTolerance, 5)}});
  EXPECT_FALSE(s[0].infeasible);
  EXPECT_TRUE(s[1].infeasible);
  EXPECT_EQ(s[1].overlaps, 0);  // 1.5e-6 m from a
}

TEST(FormatMetresTest, TwoDigitsInReadableUnits) {
  EXPECT_EQ(FormatMetres(0.0), "0 m");
  EXPECT_EQ(FormatMetres(2.2e-13), "2.2e-13 m");
  EXPECT_EQ(FormatMetres(4.1e-3), "4.1 mm");
  EXPECT_EQ(FormatMetres(0.163), "0.16 m");
}

class UnwrapTest : public ::testing::Test {
 protected:
  static constexpr double kR = 0.8, kLength = 4.0;
  std::shared_ptr<const Solid> solid_ = MakeBladeSolid(
      bladepath::testing::CircleBlade(kR, kLength), 0.2, 0.8, "solid");
};

TEST_F(UnwrapTest, ArcLengthOnTheCylinderIsRPhi) {
  double s0 = 0, s1 = 0;
  const BladeLoftFace* loft = BladeLoftOf(*solid_, &s0, &s1);
  ASSERT_NE(loft, nullptr);
  EXPECT_EQ(s0, 0.2);
  EXPECT_EQ(s1, 0.8);
  const BladeUnwrap unwrap(*loft);
  const BladeUnwrap::Section sec = unwrap.SectionAt(0.5);
  EXPECT_NEAR(sec.leading_edge, M_PI * kR, 1e-6 * kR);
  EXPECT_NEAR(sec.side_length, kTwoPi * kR, 1e-6 * kR);
  EXPECT_NEAR(sec.period, sec.side_length, 1e-9);  // no trailing-edge gap
  for (double s : {0.25, 0.5, 0.71}) {
    for (double phi : {0.3, 1.9, M_PI, 4.4, 6.0}) {
      const Eigen::Vector2d us = unwrap.Locate(loft->SurfacePoint(phi, s));
      EXPECT_NEAR(us.x(), kR * phi, 1e-6 * kR) << phi;
      EXPECT_NEAR(us.y(), s, 1e-9);
      // Off the surface, the in-plane nearest point's u.
      const Vec3 out =
          1.1 * loft->SurfacePoint(phi, s) - Vec3(0, 0, 0.1 * kLength * s);
      EXPECT_NEAR(unwrap.Locate(out).x(), kR * phi, 1e-6 * kR) << phi;
    }
  }
}

TEST_F(UnwrapTest, PathRoundTheTrailingEdgeContinues) {
  double s0 = 0, s1 = 0;
  const BladeUnwrap unwrap(*BladeLoftOf(*solid_, &s0, &s1));
  // From phi = 0.2 backwards over the trailing edge to phi = 2 pi - 0.2.
  Path p(5, 3);
  for (int i = 0; i < 5; ++i) {
    const double phi = 0.2 - 0.1 * i;
    p.row(i) = unwrap.loft()
                   .SurfacePoint(phi < 0 ? phi + kTwoPi : phi, 0.4 + 0.01 * i)
                   .transpose();
  }
  const std::vector<Eigen::Vector2d> us = unwrap.LocatePath(p);
  ASSERT_EQ(us.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(us[i].x(), kR * (0.2 - 0.1 * i), 1e-5 * kR) << i;
  }
}

TEST_F(UnwrapTest, CurvatureMapAndForbiddenZones) {
  double s0 = 0, s1 = 0;
  const BladeUnwrap unwrap(*BladeLoftOf(*solid_, &s0, &s1));
  // kappa r^2 / 2 = 0.05^2 / 1.6 = 1.5625e-3 m: forbidden under a tolerance
  // of 1.5e-3 m, allowed under 1.6e-3 m.
  Robot robot;
  robot.foot_radius = 0.05;
  for (double tolerance : {1.5e-3, 1.6e-3}) {
    robot.foot_tolerance = tolerance;
    const auto grid = CurvatureGrid(unwrap, s0, s1, 4, 12, robot);
    ASSERT_EQ(grid.size(), 4u);
    for (const auto& row : grid) {
      ASSERT_EQ(row.size(), 12u);
      for (const CurvatureSample& c : row) {
        EXPECT_NEAR(c.kappa, 1.0 / kR, 1e-4 / kR);
        EXPECT_NEAR(c.u, kR * c.phi, 1e-6 * kR);
        EXPECT_EQ(c.forbidden, tolerance < 1.55e-3);
      }
    }
  }
  for (const auto& row : CurvatureGrid(unwrap, s0, s1, 2, 3, std::nullopt)) {
    for (const CurvatureSample& c : row) EXPECT_FALSE(c.forbidden);
  }
}

TEST(BladeLoftOfTest, NoneForOtherSolids) {
  const auto solid = MakeSolid(
      {{"type", "cylinder"}, {"radius", 1.0}, {"z_min", 0.0}, {"z_max", 2.0}});
  double s0 = 0, s1 = 0;
  EXPECT_EQ(BladeLoftOf(*solid, &s0, &s1), nullptr);
}

}  // namespace
}  // namespace bladepath::compare
