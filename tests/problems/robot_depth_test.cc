// QuadricChordDepth (problems/robot_depth.h): closed forms on a cylinder,
// an edge's tie, and an upper bound that dense sampling cannot beat; and
// BoundedChordDepth's agreement with it.
#include "problems/robot_depth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "problems/problem.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

std::shared_ptr<const Solid> Cylinder(double radius, double z_max) {
  return MakeSolid({{"type", "cylinder"},
                    {"radius", radius},
                    {"z_min", 0.0},
                    {"z_max", z_max}});
}

// Across the cylinder's top edge, from the side s1 below the rim to the cap
// s2 in from it, in the plane y = 0: at t the side is t s2 away and the cap
// s1 (1 - t), so the depth is largest where they meet, t = s1 / (s1 + s2),
// at s1 s2 / (s1 + s2).
TEST(ChordDepth, AcrossAnEdgeTheTwoFacesMeet) {
  const double R = 0.95, H = 3.0;
  const std::shared_ptr<const Solid> solid = Cylinder(R, H);
  for (const auto& [s1, s2] :
       {std::pair{0.04, 0.04}, std::pair{0.03, 0.07}, std::pair{0.1, 0.01}}) {
    const Vec3 a(R, 0.0, H - s1), b(R - s2, 0.0, H);
    const ChordDepth cd = QuadricChordDepth(*solid, a, b);
    const double expected = s1 * s2 / (s1 + s2);
    EXPECT_TRUE(cd.converged) << s1 << " " << s2;
    EXPECT_GE(cd.depth, expected - 1e-15) << s1 << " " << s2;
    EXPECT_NEAR(cd.depth, expected, 2e-12) << s1 << " " << s2;
    EXPECT_NEAR(cd.t, s1 / (s1 + s2), 1e-6) << s1 << " " << s2;
    EXPECT_LE(cd.lower, cd.depth);
  }
}

TEST(ChordDepth, ThroughACylinderIsRMinusTheClosestApproach) {
  const double R = 1.0;
  const std::shared_ptr<const Solid> solid = Cylinder(R, 10.0);
  // From outside to the side: the closest approach to the axis falls
  // inside the solid, between any fixed samples.
  const Vec3 a(1.7, -0.3, 4.0), b(std::cos(2.2), std::sin(2.2), 4.3);
  const double cross = a.x() * b.y() - a.y() * b.x();
  const double closest = std::abs(cross) / (b - a).head<2>().norm();
  const ChordDepth cd = QuadricChordDepth(*solid, a, b);
  EXPECT_GE(cd.depth, R - closest - 1e-15);
  EXPECT_NEAR(cd.depth, R - closest, 2e-12);
  // Outside altogether: exactly 0.
  EXPECT_EQ(
      QuadricChordDepth(*solid, Vec3(1.0, 0.0, 3.0), Vec3(1.0, 1.0, 3.0)).depth,
      0.0);
}

// On the paper's non-convex middle part (a concave pressure face) and the
// tip's cone, 20001 samples of Penetration never exceed the bound, and the
// bound exceeds their maximum by no more than their spacing allows.
TEST(ChordDepth, BoundsDenseSamplingOnTheRobotParts) {
  for (const char* file : {"middle", "tip"}) {
    const Problem p = LoadProblem(
        testing::SourcePath(std::string("problems/robot/") + file + ".json"));
    const Path line = StraightLinePath(p);
    int inside = 0;
    for (Eigen::Index i = 0; i + 1 < line.rows(); i += 3) {
      // The straight line's chords run deep; perturb them off it too.
      const Vec3 a = line.row(i).transpose();
      const Vec3 b = line.row(i + 1).transpose() + Vec3(0.01, -0.02, 0.0);
      const ChordDepth cd = QuadricChordDepth(*p.solid, a, b);
      double dense = 0.0;
      constexpr int kDense = 20000;
      for (int k = 0; k <= kDense; ++k) {
        const double t = static_cast<double>(k) / kDense;
        dense = std::max(dense, p.solid->Penetration(a + t * (b - a)));
      }
      inside += dense > 0.0;
      EXPECT_TRUE(cd.converged) << file << " " << i;
      EXPECT_LE(dense, cd.depth) << file << " " << i;
      EXPECT_LE(cd.depth - dense, (b - a).norm() / kDense + 1e-12)
          << file << " " << i;
    }
    EXPECT_GT(inside, 0) << file;
  }
}

// The generic bound on quadric solids, whose roots it does not use: its
// bracket overlaps QuadricChordDepth's and lies within its own tolerance,
// across the cylinder's edge, through it, and on middle and tip.
TEST(BoundedChordDepth, AgreesWithTheQuadricBracket) {
  std::vector<std::pair<std::shared_ptr<const Solid>, std::pair<Vec3, Vec3>>>
      cases;
  const std::shared_ptr<const Solid> cylinder = Cylinder(0.95, 3.0);
  cases.push_back({cylinder, {Vec3(0.95, 0.0, 2.97), Vec3(0.88, 0.0, 3.0)}});
  cases.push_back(
      {cylinder,
       {Vec3(1.7, -0.3, 1.0), Vec3(std::cos(2.2), std::sin(2.2), 1.3)}});
  for (const char* file : {"middle", "tip"}) {
    const Problem p = LoadProblem(
        testing::SourcePath(std::string("problems/robot/") + file + ".json"));
    const Path line = StraightLinePath(p);
    for (Eigen::Index i = 0; i + 1 < line.rows(); i += 4) {
      cases.push_back({p.solid,
                       {line.row(i).transpose(),
                        line.row(i + 1).transpose() + Vec3(0.01, -0.02, 0.0)}});
    }
  }
  int inside = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const Solid& solid = *cases[i].first;
    const auto& [a, b] = cases[i].second;
    const ChordDepth exact = QuadricChordDepth(solid, a, b);
    const ChordDepth bound = BoundedChordDepth(solid, a, b);
    inside += exact.depth > 1e-3;
    EXPECT_TRUE(bound.converged) << i;
    EXPECT_LE(bound.lower, exact.depth) << i;
    EXPECT_LE(exact.lower, bound.depth) << i;
    EXPECT_LE(bound.depth - exact.lower, kBoundedChordDepthTolerance + 1e-12)
        << i;
  }
  EXPECT_GE(inside, 3);
  // Outside the cylinder, beside it: the first samples settle it.
  const ChordDepth out =
      BoundedChordDepth(*cylinder, Vec3(1.0, 0.0, 1.5), Vec3(1.0, 1.0, 1.5));
  EXPECT_LE(out.depth, kBoundedChordDepthTolerance);
  EXPECT_EQ(out.lower, 0.0);
}

}  // namespace
}  // namespace bladepath
