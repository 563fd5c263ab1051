// The robot's shared metrics against closed forms on a cylinder.
#include "problems/robot_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// Radius R, z from 0 to 10: the end faces are far from every point used.
std::shared_ptr<const Solid> Cylinder(double radius) {
  return MakeSolid({{"type", "cylinder"},
                    {"radius", radius},
                    {"z_min", 0.0},
                    {"z_max", 10.0}});
}

Vec3 OnSide(double radius, double theta, double z) {
  return Vec3(radius * std::cos(theta), radius * std::sin(theta), z);
}

TEST(RobotMetrics, SegmentDepthThroughACylinderIsRMinusTheMidpointsDistance) {
  const double R = 0.95;
  const std::shared_ptr<const Solid> solid = Cylinder(R);
  // Chords between side points at several angles and heights.
  for (double dtheta : {0.3, 1.0, 2.0}) {
    for (double dz : {0.0, 0.4, 1.5}) {
      const Vec3 a = OnSide(R, 0.2, 3.0);
      const Vec3 b = OnSide(R, 0.2 + dtheta, 3.0 + dz);
      const Vec3 mid = 0.5 * (a + b);
      const double expected = R - std::hypot(mid.x(), mid.y());
      EXPECT_NEAR(SegmentDepth(*solid, a, b), expected, 1e-12)
          << dtheta << " " << dz;
    }
  }
  // A segment outside the solid does not enter it.
  EXPECT_EQ(SegmentDepth(*solid, Vec3(1.0, 0.0, 3.0), Vec3(1.0, 1.0, 3.0)),
            0.0);
}

TEST(RobotMetrics, SegmentDepthFindsAnOffSampleDeepestPoint) {
  // From outside to the side: the chord's closest approach to the axis,
  // |a x b| / |b - a| in the plane, falls between samples.
  const double R = 1.0;
  const std::shared_ptr<const Solid> solid = Cylinder(R);
  const Vec3 a(1.7, -0.3, 4.0), b = OnSide(R, 2.2, 4.0);
  const double cross = a.x() * b.y() - a.y() * b.x();
  const double closest = std::abs(cross) / (b - a).norm();
  EXPECT_NEAR(SegmentDepth(*solid, a, b), R - closest, 1e-9);
}

TEST(RobotMetrics, FootDeviationOnACylinderIsExact) {
  for (double R : {0.1, 0.95, 5.0}) {
    const std::shared_ptr<const Solid> solid = Cylinder(R);
    for (double r : {0.01, 0.05, 0.09}) {
      const double expected = R - std::sqrt(R * R - r * r);
      for (double theta : {0.0, 0.7, 2.5}) {
        EXPECT_NEAR(FootDeviation(*solid, OnSide(R, theta, 4.0), r), expected,
                    1e-12 * R)
            << R << " " << r << " " << theta;
      }
    }
  }
}

TEST(RobotMetrics, FootDeviationOnAnEllipsoidTakesTheSharperAxis) {
  // x^2/a^2 + y^2/b^2 + z^2/c^2 < 1. At the pole (0, 0, c) the surface
  // leaves the tangent plane z = c by c (1 - sqrt(1 - r^2 / a^2)) at
  // distance r along x (a < b), the largest over the disc.
  const double a = 0.3, b = 0.5, c = 0.4, r = 0.06;
  const nlohmann::json A = {{-1.0 / (a * a), 0.0, 0.0},
                            {0.0, -1.0 / (b * b), 0.0},
                            {0.0, 0.0, -1.0 / (c * c)}};
  const std::shared_ptr<const Solid> solid =
      MakeSolid({{"type", "quadrics"},
                 {"faces",
                  {{{"name", "ellipsoid"},
                    {"A", A},
                    {"b", {0.0, 0.0, 0.0}},
                    {"c", 1.0}}}}});
  EXPECT_NEAR(FootDeviation(*solid, Vec3(0.0, 0.0, c), r),
              c * (1.0 - std::sqrt(1.0 - r * r / (a * a))), 1e-13);
}

TEST(RobotMetrics, AFootOverAnEdgeDeviatesByItsOverhang) {
  // On the top face's middle the plane is flat; at its rim a foot of radius
  // r hangs over the cylinder's edge and misses the surface.
  const std::shared_ptr<const Solid> solid = Cylinder(1.0);
  EXPECT_NEAR(FootDeviation(*solid, Vec3(0.0, 0.0, 10.0), 0.05), 0.0, 1e-12);
  EXPECT_GT(FootDeviation(*solid, Vec3(0.99, 0.0, 10.0), 0.05), 0.01);
}

// The foot plane passes through the footprint: d off a cylinder of radius R
// (outside, along the radius) the rim along the circle is the sagitta
// sigma = R - sqrt(R^2 - r^2) below the surface's tangent plane, so d + sigma
// below the foot; along the axis d. Over the flat top face, d exactly.
TEST(RobotMetrics, AFootprintOffTheSurfaceDeviatesByItsDistance) {
  const double R = 0.95, r = 0.05;
  const double sigma = R - std::sqrt(R * R - r * r);
  const std::shared_ptr<const Solid> solid = Cylinder(R);
  for (double d : {1e-4, 0.002, 0.02, 0.06}) {
    EXPECT_NEAR(FootDeviation(*solid, OnSide(R + d, 0.7, 4.0), r), d + sigma,
                1e-12)
        << d;
    EXPECT_NEAR(FootDeviation(*solid, Vec3(0.1, -0.2, 10.0 + d), r), d, 1e-12)
        << d;
  }
  // Its margin: tolerance 0.002 m, 1 mm off the side.
  Robot robot;
  robot.step_max = 1.0;
  robot.foot_radius = r;
  robot.foot_tolerance = 0.002;
  Path path(3, 3);
  path.row(0) = OnSide(R, 0.0, 4.0).transpose();
  path.row(1) = OnSide(R + 0.001, 0.05, 4.0).transpose();
  path.row(2) = OnSide(R, 0.1, 4.0).transpose();
  const RobotMetrics m = ComputeRobotMetrics(*solid, robot, path);
  EXPECT_NEAR(m.min_foot_margin, 0.002 - 0.001 - sigma, 1e-12);
  EXPECT_NEAR(m.start_foot_margin, 0.002 - sigma, 1e-12);
  // 3 mm off: the footprint is forbidden, and the status rule names it.
  path.row(1) = OnSide(R + 0.003, 0.05, 4.0).transpose();
  const RobotMetrics off = ComputeRobotMetrics(*solid, robot, path);
  EXPECT_NEAR(off.min_foot_margin, 0.002 - 0.003 - sigma, 1e-12);
  EXPECT_EQ(RobotViolation(robot, off).rfind("min_foot_margin", 0), 0u)
      << RobotViolation(robot, off);
}

// Inside a spherical cavity of radius R (the solid is the shell out to 3 R)
// the wall curves towards the foot: a sample at rho from the centre of a
// foot d off the wall is |sigma(rho) - d| < d for sigma(rho) < 2 d, so the
// centre's d is the deviation.
TEST(RobotMetrics, OffAConcaveWallTheCentreCounts) {
  const double R = 1.0, r = 0.05, d = 0.005;
  const nlohmann::json A = {{1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}};
  const std::shared_ptr<const Solid> solid = MakeSolid(
      {{"type", "quadrics"},
       {"faces",
        {{{"name", "cavity"}, {"A", A}, {"b", {0.0, 0.0, 0.0}}, {"c", -R * R}},
         {{"name", "outer"},
          {"A", {{-1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}, {0.0, 0.0, -1.0}}},
          {"b", {0.0, 0.0, 0.0}},
          {"c", 9.0}}}}});
  ASSERT_LT(R - std::sqrt(R * R - r * r), 2.0 * d);
  EXPECT_NEAR(FootDeviation(*solid, Vec3(0.0, 0.0, R - d), r), d, 1e-12);
}

TEST(RobotMetrics, StepsAndMarginsOfAPath) {
  const double R = 0.95, r = 0.05;
  const std::shared_ptr<const Solid> solid = Cylinder(R);
  Robot robot;
  robot.step_max = 0.2;
  robot.foot_radius = r;
  robot.foot_tolerance = 0.002;
  Path path(4, 3);
  const double dthetas[] = {0.0, 0.1, 0.3, 0.35};
  for (int i = 0; i < 4; ++i) {
    path.row(i) = OnSide(R, dthetas[i], 2.0).transpose();
  }
  const RobotMetrics m = ComputeRobotMetrics(*solid, robot, path);
  EXPECT_EQ(m.steps, 3);
  EXPECT_NEAR(m.max_step, 2 * R * std::sin(0.1), 1e-15);
  EXPECT_NEAR(m.min_step, 2 * R * std::sin(0.025), 1e-15);
  EXPECT_NEAR(m.min_foot_margin, 0.002 - (R - std::sqrt(R * R - r * r)), 1e-12);
  EXPECT_NEAR(m.max_segment_depth, R - R * std::cos(0.1), 1e-12);
}

TEST(RobotMetrics, NonFiniteWaypointsGiveNaN) {
  const std::shared_ptr<const Solid> solid = Cylinder(1.0);
  Robot robot;
  robot.step_max = 0.2;
  robot.foot_radius = 0.05;
  Path path(2, 3);
  path << 1.0, 0.0, 1.0, std::nan(""), 0.0, 1.0;
  const RobotMetrics m = ComputeRobotMetrics(*solid, robot, path);
  EXPECT_TRUE(std::isnan(m.max_step));
  EXPECT_TRUE(std::isnan(m.min_foot_margin));
  EXPECT_NE(RobotViolation(robot, m), "");
}

TEST(RobotMetrics, OutwardNormalOfACylinderIsRadial) {
  const std::shared_ptr<const Solid> solid = Cylinder(2.0);
  const Vec3 n = OutwardNormal(*solid, OnSide(2.0, 0.8, 3.0));
  EXPECT_NEAR((n - Vec3(std::cos(0.8), std::sin(0.8), 0.0)).norm(), 0.0, 1e-14);
}

}  // namespace
}  // namespace bladepath
