// A blade of circles is a cylinder: its lofted surface, curvatures and F
// against the cylinder's closed forms, and Ipopt and Ceres reaching the
// cylinder's closed-form optimum on it in both feasibility modes, with the
// sections blended as windIO 1.x (chord-wise) and 2.x (by arc length) do.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "problems/blade/blade_loft.h"
#include "problems/blade/blade_solid.h"
#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/registry.h"
#include "tests/problems/blade/blade_examples.h"

namespace bladepath {
namespace {

using testing::kTwoPi;
using testing::Loft;

// The blade of circles as a windIO `major` file gives it.
BladeOuterShape CircleBladeOf(int major, double radius, double length) {
  BladeOuterShape b = testing::CircleBlade(radius, length);
  b.windio_major = major;
  return b;
}

class CircleBladeTest : public ::testing::TestWithParam<int> {};

TEST_P(CircleBladeTest, IsTheCylinder) {
  const double radius = 0.95;
  const auto face = Loft(CircleBladeOf(GetParam(), radius, 4.0));
  double worst = 0.0;
  for (int j = 0; j <= 20; ++j) {
    const double s = j / 20.0;
    for (int i = 0; i < 1000; ++i) {
      const Vec3 x = face->SurfacePoint(kTwoPi * (i + 0.37) / 1000, s);
      worst = std::max(worst, std::abs(x.head<2>().norm() - radius));
      EXPECT_NEAR(x.z(), 4.0 * s, 1e-12);
    }
  }
  EXPECT_LE(worst, 1e-9 * radius);
  // Curvatures 0 along the axis and 1/R round it; F = R - rho near it.
  for (double angle : {0.2, 1.0, 2.5, 4.0, 6.0}) {
    for (double rho : {radius, 0.9, 1.3}) {
      const Vec3 p(rho * std::cos(angle), rho * std::sin(angle), 1.7);
      EXPECT_NEAR(face->Value(p), radius - rho, 1e-9);
      if (rho != radius) continue;
      // From F's Hessian, against the section curve's own curvature
      // |p_f x p_ff| / |p_f|^3 (the span direction is straight), and
      // against 1/R to the spline's O(h^2) curvature error.
      const Eigen::Vector2d k = PrincipalCurvatures(*face, p);
      const double s = face->surface().SpanAt(p.z());
      const double phi = face->NearestInPlane(p.head<2>(), s).t;
      const BladeSurface::Section c = face->surface().Eval(phi, s);
      const double own =
          std::abs(c.p_f.x() * c.p_ff.y() - c.p_f.y() * c.p_ff.x()) /
          std::pow(c.p_f.norm(), 3);
      EXPECT_NEAR(k[0], 0.0, 1e-9);
      EXPECT_NEAR(k[1], own, 1e-9 * own);
      EXPECT_NEAR(k[1], 1.0 / radius, 1e-4 / radius);
    }
  }
}

// The circle blade reproduces the cylinder's closed-form discrete optimum;
// read as windIO 2.x on a tilted straight axis (its sections normal to the
// axis: a tilted cylinder) it does too, in the axis frame.
TEST_P(CircleBladeTest, ReachesCylinderOptimumWithIpoptAndCeres) {
  const double radius = 0.95;
  std::vector<std::pair<BladeOuterShape, Mat3>> cases = {
      {CircleBladeOf(GetParam(), radius, 4.0), Mat3::Identity()}};
  if (GetParam() == 2) {
    BladeOuterShape tilted = CircleBladeOf(2, radius, 4.0);
    tilted.ref_x = testing::Curve({0.0, 1.0}, {0.0, 0.6});
    tilted.ref_y = testing::Curve({0.0, 1.0}, {0.0, -0.4});
    const Mat3 m = BladeSurface(tilted, "blade").PlaneAt(0.5).m;
    cases.emplace_back(tilted, m);
  }
  for (const auto& [blade, frame] : cases) {
    Problem problem;
    problem.name = "circle-blade";
    problem.solid = MakeBladeSolid(blade, 0.0, 1.0, "solid");
    const double dtheta = -0.75 * M_PI, dz = 2.0, z0 = 0.8;
    problem.start = frame * Vec3(radius, 0.0, z0);
    problem.goal = frame * Vec3(radius * std::cos(dtheta),
                                radius * std::sin(dtheta), z0 + dz);
    problem.num_waypoints = 30;
    const double expected =
        CylinderOptimalEnergy(radius, dtheta, dz, problem.num_waypoints);
    const bool tilted = !frame.isIdentity();
    for (Feasibility feasibility :
         {Feasibility::kOutside, Feasibility::kOnSurface}) {
      problem.feasibility = feasibility;
      for (const std::string name : {"ipopt", "ceres"}) {
        const std::unique_ptr<Solver> solver = MakeSolver(name);
        const SolveRequest request = BuildRequest(problem, *solver, {});
        const SolveResult r = solver->Solve(problem, request);
        EXPECT_NEAR(r.metrics.energy, expected, 1e-8 * expected)
            << name << " " << FeasibilityName(feasibility)
            << (tilted ? " tilted " : " ") << r.details.dump();
        EXPECT_LE(r.metrics.max_penetration, 1e-9) << name;
        if (feasibility == Feasibility::kOnSurface) {
          EXPECT_LE(r.metrics.max_surface_gap, 1e-9) << name;
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(WindioVersions, CircleBladeTest,
                         ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "windio" + std::to_string(info.param);
                         });

}  // namespace
}  // namespace bladepath
