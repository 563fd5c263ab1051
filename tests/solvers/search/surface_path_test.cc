// The surface grid's shortest path (search/surface_path.h): the loft's grid
// lies on the loft, the grid path on a blade of circles is the cylinder's
// helix to the grid's direction error and takes the shorter way round, its
// waypoints are on the boundary, and quadric solids have no grid. On
// IEA-15's root-to-tip path the start settles both backends in one basin,
// no higher than the one the straight line (eq. 15) reaches.
#include "solvers/search/surface_path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "problems/blade/blade_loft.h"
#include "problems/blade/blade_solid.h"
#include "problems/metrics.h"
#include "problems/problem.h"
#include "tests/problems/blade/blade_examples.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using testing::CircleBlade;
using testing::kTwoPi;

TEST(SurfacePath, LoftGridPointsLieOnTheLoft) {
  const std::shared_ptr<const BladeLoftFace> face =
      testing::Loft(testing::NacaBlade());
  const BladeSurface& surface = face->surface();
  const double z0 = surface.Z(0.1).v, z1 = surface.Z(0.9).v;
  const std::unique_ptr<SurfaceGrid> grid =
      face->SampleGrid(Vec3(-10, -10, z0), Vec3(10, 10, z1), 0.01 * (z1 - z0));
  ASSERT_NE(grid, nullptr);
  EXPECT_TRUE(grid->periodic_u);
  EXPECT_GE(grid->nv, 101);
  for (int j = 0; j < grid->nv; j += 7) {
    for (int i = 0; i < grid->nu; i += 5) {
      const Vec3 x = grid->Point(i, j);
      EXPECT_NEAR(face->Value(x), 0.0, 1e-9) << i << " " << j;
    }
  }
  // The rows run from z0 to z1, and u wraps at the trailing edge: the last
  // point is the pressure side's trailing-edge point, the first the
  // suction side's.
  EXPECT_NEAR(grid->Point(0, 0).z(), z0, 1e-9);
  EXPECT_NEAR(grid->Point(0, grid->nv - 1).z(), z1, 1e-9);
  const double s = surface.SpanAt(grid->Point(0, 3).z());
  EXPECT_LE((grid->Point(0, 3) - face->SurfacePoint(0.0, s)).norm(), 1e-9);
  EXPECT_LE(
      (grid->Point(grid->nu - 1, 3) - face->SurfacePoint(kTwoPi, s)).norm(),
      1e-9);
}

Problem CircleBladeProblem(double dtheta, Feasibility feasibility) {
  const double radius = 0.95;
  Problem problem;
  problem.name = "circle-blade";
  problem.solid = MakeBladeSolid(CircleBlade(radius, 4.0), 0.0, 1.0, "solid");
  problem.start = Vec3(radius, 0.0, 0.8);
  problem.goal =
      Vec3(radius * std::cos(dtheta), radius * std::sin(dtheta), 2.8);
  problem.num_waypoints = 30;
  problem.feasibility = feasibility;
  return problem;
}

TEST(SurfacePath, CircleBladeGridPathIsTheHelix) {
  for (const double dtheta : {-0.75 * M_PI, 0.6 * M_PI, 0.1}) {
    const Problem p = CircleBladeProblem(dtheta, Feasibility::kOnSurface);
    const search::SurfacePath r = search::ShortestSurfacePath(p);
    ASSERT_TRUE(r.run);
    // The helix (the geodesic) the shorter way round.
    const double helix = std::hypot(0.95 * std::abs(dtheta), 2.0);
    // 16 grid directions: at most ~2.7 % longer between two of them; the
    // grid's chords across the curved section make it shorter only by
    // O(spacing^2 k).
    EXPECT_GE(r.length, helix * (1 - 1e-3)) << dtheta;
    EXPECT_LE(r.length, helix * 1.03) << dtheta;
    ASSERT_EQ(r.path.rows(), p.num_waypoints);
    EXPECT_EQ(r.path.row(0), p.start.transpose());
    EXPECT_EQ(r.path.row(p.num_waypoints - 1), p.goal.transpose());
    // Which way round: the middle waypoint's angle lies between the ends'
    // on the short side.
    const Vec3 mid = r.path.row(p.num_waypoints / 2).transpose();
    EXPECT_NEAR(std::atan2(mid.y(), mid.x()), 0.5 * dtheta, 0.1 * M_PI)
        << dtheta;
    for (int i = 1; i + 1 < p.num_waypoints; ++i) {
      const Vec3 x = r.path.row(i).transpose();
      EXPECT_LE(std::abs(p.solid->BoundaryDistance(x)), 1e-9) << i;
    }
  }
}

TEST(SurfacePath, QuadricSolidsHaveNoGrid) {
  for (const std::string part : {"root", "middle", "tip"}) {
    const search::SurfacePath r =
        search::ShortestSurfacePath(testing::LoadPart(part, "on_surface"));
    EXPECT_FALSE(r.run) << part;
    EXPECT_EQ(r.path.rows(), 0) << part;
  }
}

TEST(SurfacePath, BackendsStartThereOnABladeOnly) {
  const Problem blade =
      CircleBladeProblem(-0.75 * M_PI, Feasibility::kOnSurface);
  const Problem part = testing::LoadPart("root", "on_surface");
  for (const std::string name : {"ipopt", "ceres"}) {
    EXPECT_EQ(testing::SolveWith(name, blade).details.at("init"),
              "surface_path")
        << name;
    EXPECT_NE(
        testing::SolveWith(name, blade, {{"search.surface_path", "false"}})
            .details.at("init"),
        "surface_path")
        << name;
    EXPECT_NE(testing::SolveWith(name, part).details.at("init"), "surface_path")
        << name;
  }
}

// IEA-15 root to tip (N = 400, on the surface): the path has several
// local optima that differ by the way it runs over the twisted suction
// side. From the surface path both backends settle in the same one, no
// higher than the straight line's (the local solver alone).
TEST(SurfacePath, RootToTipBothBackendsOneBasin) {
  const Problem p =
      LoadProblem(testing::SourcePath("problems/blades/root-to-tip.json"));
  const SolveResult ipopt = testing::SolveWith("ipopt", p);
  const SolveResult ceres = testing::SolveWith("ceres", p);
  ASSERT_TRUE(IsSuccess(ipopt.status)) << StatusName(ipopt.status);
  ASSERT_TRUE(IsSuccess(ceres.status)) << StatusName(ceres.status);
  EXPECT_EQ(ipopt.details.at("init"), "surface_path");
  EXPECT_NEAR(
      testing::RelativeError(ceres.metrics.energy, ipopt.metrics.energy), 0.0,
      1e-9);
  EXPECT_LE(ipopt.metrics.max_surface_gap, 1e-9);
  EXPECT_LE(ceres.metrics.max_surface_gap, 1e-9);
  const SolveResult alone =
      testing::SolveWith("ipopt", p, {{"search.strategy", "none"}});
  ASSERT_TRUE(IsSuccess(alone.status)) << StatusName(alone.status);
  EXPECT_LE(ipopt.metrics.energy, alone.metrics.energy * (1 + 1e-12));
}

}  // namespace
}  // namespace bladepath
