// The foot set (solvers/constraints/foot.h): its value is the metric's
// FootDeviation (to 1e-12 m), its gradient matches differences of that value,
// and on a circular cone it keeps the path where the surface is flat enough for
// the foot, the boundary of which the first-order sagitta predicts.
#include "solvers/constraints/foot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "problems/robot_metrics.h"
#include "solvers/constraints/robot_sets.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

constexpr double kFootRadius = 0.05;
constexpr double kFootTolerance = 0.002;
// Footprints need a radius of normal curvature of at least r^2 / (2 tol)
// to first order (the sagitta r^2 / 2R): 0.625 m.
constexpr double kCriticalRadius =
    kFootRadius * kFootRadius / (2.0 * kFootTolerance);

// A circular cone, radius a (1 - z / h) at height z: its half-angle alpha
// has tan alpha = a / h, and round the axis the normal section's radius of
// curvature is the circle's radius over cos alpha.
constexpr double kConeA = 1.0, kConeH = 2.0;
double NormalRadius(const Vec3& p) {
  const double cos_alpha = kConeH / std::hypot(kConeA, kConeH);
  return p.head<2>().norm() / cos_alpha;
}
Vec3 OnCone(double z, double phi) {
  const double rho = kConeA * (1.0 - z / kConeH);
  return Vec3(rho * std::cos(phi), rho * std::sin(phi), z);
}

// Central differences of the metric's FootDeviation at `at`, step h.
Vec3 FootDeviationFd(const Solid& solid, const Vec3& at, double h) {
  Vec3 fd;
  for (int k = 0; k < 3; ++k) {
    Vec3 plus = at, minus = at;
    plus[k] += h;
    minus[k] -= h;
    fd[k] = (FootDeviation(solid, plus, kFootRadius) -
             FootDeviation(solid, minus, kFootRadius)) /
            (2 * h);
  }
  return fd;
}

// From one side of the cone to the other at z = 0.7 (normal radius 0.727 m):
// the unconstrained path climbs towards the apex, where the cone is too
// sharp for the foot.
Problem Cone(int n, double step_max) {
  const Vec3 start = OnCone(0.7, -M_PI / 2), goal = OnCone(0.7, M_PI / 2);
  nlohmann::json j = {{"name", "foot-cone"},
                      {"solid",
                       {{"type", "elliptic_cone"},
                        {"semi_axis_a", kConeA},
                        {"semi_axis_b", kConeA},
                        {"apex_z", kConeH},
                        {"z_min", 0.0},
                        {"z_max", 1.8}}},
                      {"start", {start.x(), start.y(), start.z()}},
                      {"goal", {goal.x(), goal.y(), goal.z()}},
                      {"waypoints", n},
                      {"feasibility", "outside"},
                      {"robot",
                       {{"step_max", step_max},
                        {"foot_radius", kFootRadius},
                        {"foot_tolerance", kFootTolerance}}}};
  return ParseProblem(j);
}

// Five footprints on the cone, climbing from z = 0.4 to 1.2 as they turn.
Path ClimbingPath() {
  Path path(5, 3);
  for (int i = 0; i < 5; ++i) {
    path.row(i) = OnCone(0.4 + 0.2 * i, -1.0 + 0.5 * i).transpose();
  }
  return path;
}

TEST(FootSet, ValueIsTheMetricsAndGradientMatchesDifferences) {
  const Problem p = Cone(5, 1.0);
  const Path path = ClimbingPath();
  // Ipopt's form (pruned, every row kept): exact values and gradients.
  const std::vector<int> all_rows = {-1, 1, 1, 1, -1};
  const constraints::FootSet set(*p.solid, path, kFootRadius, kFootTolerance,
                                 true, &all_rows);
  // Ceres's (screened): the same values, and inside the bound (1.6 and
  // 1.9 mm < 2 mm) no gradient, which its zero penalty does not use.
  const constraints::FootSet screened(*p.solid, path, kFootRadius,
                                      kFootTolerance);
  ASSERT_EQ(set.num_rows(), 3);  // the free footprints 1..3
  ASSERT_EQ(screened.num_rows(), 3);
  const double h = 1e-5;
  for (int row = 0; row < 3; ++row) {
    EXPECT_EQ(set.first_waypoint(row), row + 1);
    // Off the surface a little (24 um, counted in the deviation): the
    // metric projects first.
    const Vec3 p0 = path.row(row + 1).transpose() + Vec3(1e-5, -2e-5, 1e-5);
    const constraints::RowEval e = set.Evaluate(row, &p0, true);
    // The set's rim sampling finds the metric's maximum.
    EXPECT_NEAR(e.value, FootDeviation(*p.solid, p0, kFootRadius), 1e-12);
    const constraints::RowEval es = screened.Evaluate(row, &p0, true);
    EXPECT_EQ(es.value, e.value) << row;
    if (es.value <= kFootTolerance) {
      EXPECT_TRUE(es.gradient.isZero()) << row;
      // Reused a hair away, still well inside the bound.
      const Vec3 p1 = p0 + Vec3(1e-6, 0.0, 0.0);
      EXPECT_EQ(screened.Evaluate(row, &p1, true).value, es.value) << row;
    } else {
      EXPECT_EQ(es.gradient, e.gradient) << row;
    }
    EXPECT_EQ(set.upper(row), kFootTolerance);
    // The deviation grows towards the apex: a nonzero gradient to check.
    EXPECT_GT(e.gradient.head<3>().norm(), 1e-3);
    const Vec3 fd = FootDeviationFd(*p.solid, p0, h);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(e.gradient[k], fd[k], 1e-6 + 1e-4 * std::abs(fd[k]))
          << "row " << row << " d/dx" << k;
    }
  }
  // Pruned, at twice the tolerance: deviations 1.6, 1.86 and 2.24 mm (normal
  // radii 0.78, 0.67 and 0.56 m) against the 2 mm the pruning keeps.
  const constraints::FootSet pruned(*p.solid, path, kFootRadius,
                                    2.0 * kFootTolerance, true);
  ASSERT_EQ(pruned.num_rows(), 1);
  EXPECT_EQ(pruned.first_waypoint(0), 3);
  EXPECT_EQ(pruned.choices(), (std::vector<int>{-1, -1, -1, 1, -1}));
  const std::vector<int> keep = set.choices();
  EXPECT_EQ(constraints::FootSet(*p.solid, path, kFootRadius,
                                 2.0 * kFootTolerance, true, &keep)
                .num_rows(),
            3);
}

// A row's Jacobian where its value was just taken (Ipopt's eval_g, then
// eval_jac_g at the same x) reuses that FootDeviation: the bits a fresh set
// gives, and another point in between is not mistaken for it. The Hessian
// stays zero, as has_hessian() tells Ipopt, which then skips the set.
TEST(FootSet, ARowAtItsLastPointGivesAFreshSetsBitsAndNoHessian) {
  const Problem p = Cone(5, 1.0);
  const Path path = ClimbingPath();
  const std::vector<int> all_rows = {-1, 1, 1, 1, -1};
  const constraints::FootSet set(*p.solid, path, kFootRadius, kFootTolerance,
                                 true, &all_rows);
  EXPECT_FALSE(set.has_hessian());
  for (int row = 0; row < 3; ++row) {
    const Vec3 p0 = path.row(row + 1).transpose() + Vec3(1e-5, -2e-5, 1e-5);
    const Vec3 p1 = path.row(row + 1).transpose() + Vec3(0.0, 0.01, 0.02);
    const constraints::FootSet fresh(*p.solid, path, kFootRadius,
                                     kFootTolerance, true, &all_rows);
    const constraints::RowEval want = fresh.Evaluate(row, &p0, true);
    const constraints::FootSet fresh1(*p.solid, path, kFootRadius,
                                      kFootTolerance, true, &all_rows);
    const constraints::RowEval want1 = fresh1.Evaluate(row, &p1, true);
    ASSERT_NE(want.value, want1.value) << row;
    EXPECT_EQ(set.Evaluate(row, &p0, false).value, want.value) << row;
    const constraints::RowEval again = set.Evaluate(row, &p0, true);
    EXPECT_EQ(again.value, want.value) << row;
    EXPECT_EQ(again.gradient, want.gradient) << row;
    EXPECT_TRUE(again.hessian.isZero()) << row;
    const constraints::RowEval other = set.Evaluate(row, &p1, true);
    EXPECT_EQ(other.value, want1.value) << row;
    EXPECT_EQ(other.gradient, want1.gradient) << row;
    EXPECT_TRUE(other.hessian.isZero()) << row;
    EXPECT_EQ(set.Evaluate(row, &p0, true).gradient, want.gradient) << row;
  }
}

TEST(FootSet, ConeFootprintsKeepToTheWideEnd) {
  const Problem p = Cone(17, 0.3);
  for (const char* solver : {"ipopt", "ceres"}) {
    const SolveResult res = testing::SolveWith(solver, p);
    ASSERT_TRUE(res.metrics.robot);
    EXPECT_TRUE(IsSuccess(res.status))
        << solver << " " << StatusName(res.status) << " " << res.details.dump();
    EXPECT_GE(res.metrics.robot->min_foot_margin, -1e-9) << solver;
    // The bound is active: the sharpest footprint is at the critical radius,
    // r^2 / (2 tol) to first order, and exactly where the normal section's
    // sagitta R - sqrt(R^2 - r^2) is tol: R = (r^2 + tol^2) / (2 tol) =
    // 0.626 m (the cone's taper across the disc does not show at 1e-4).
    double sharpest = 1e9;
    for (int i = 0; i < res.waypoints.rows(); ++i) {
      sharpest = std::min(sharpest, NormalRadius(res.waypoints.row(i)));
    }
    EXPECT_NEAR(sharpest / kCriticalRadius, 1.0, 0.002) << solver;
    EXPECT_NEAR(sharpest,
                (kFootRadius * kFootRadius + kFootTolerance * kFootTolerance) /
                    (2.0 * kFootTolerance),
                1e-4)
        << solver;
    EXPECT_NEAR(res.metrics.robot->min_foot_margin, 0.0, 1e-7) << solver;
  }
  // Without the feet (foot_tolerance 1 m) the path climbs past that radius.
  Problem free = p;
  free.robot->foot_tolerance = 1.0;
  const SolveResult res = testing::SolveWith("ipopt", free);
  double sharpest = 1e9;
  for (int i = 0; i < res.waypoints.rows(); ++i) {
    sharpest = std::min(sharpest, NormalRadius(res.waypoints.row(i)));
  }
  EXPECT_LT(sharpest, 0.95 * kCriticalRadius);
}

// A footprint d off a cylinder of radius R (along the radius): the foot
// plane passes through it, so the row is d + sigma, sigma = R - sqrt(R^2 -
// r^2) the rim's sagitta, by hand: R = 1 m, r = 0.05 m, sigma = 1.2508 mm;
// d = 0.5 mm leaves the tolerance 2 mm a margin of 0.249 mm, d = 1 mm breaks
// it by 0.251 mm. Its gradient is the outward normal (the offset's), as
// differences of the metric give, and both backends' forms agree.
TEST(FootSet, AFootprintOffTheSurfaceBreaksItsRow) {
  const double R = 1.0;
  const double sigma = R - std::sqrt(R * R - kFootRadius * kFootRadius);
  nlohmann::json j = testing::CylinderProblemJson(R, 0.4, 0.3, 3);
  j["robot"] = {{"step_max", 1.0},
                {"foot_radius", kFootRadius},
                {"foot_tolerance", kFootTolerance}};
  const Problem p = ParseProblem(j);
  const double phi = 0.2;
  const Vec3 n(std::cos(phi), std::sin(phi), 0.0);
  Path path(3, 3);
  path.row(0) = p.start.transpose();
  path.row(1) = (R * n + Vec3(0.0, 0.0, 0.6)).transpose();
  path.row(2) = p.goal.transpose();
  const std::vector<int> all_rows = {-1, 1, -1};
  const constraints::FootSet set(*p.solid, path, kFootRadius, kFootTolerance,
                                 true, &all_rows);
  const constraints::FootSet screened(*p.solid, path, kFootRadius,
                                      kFootTolerance);
  for (double d : {0.0005, 0.001}) {
    const Vec3 at = (R + d) * n + Vec3(0.0, 0.0, 0.6);
    const constraints::RowEval e = set.Evaluate(0, &at, true);
    EXPECT_NEAR(e.value, d + sigma, 1e-12) << d;
    EXPECT_NEAR(kFootTolerance - e.value,
                d == 0.0005 ? 0.000249218 : -0.000250782, 1e-9)
        << d;
    const double h = 1e-5;
    const Vec3 fd = FootDeviationFd(*p.solid, at, h);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(e.gradient[k], fd[k], 1e-6) << d << " d/dx" << k;
      EXPECT_NEAR(e.gradient[k], n[k], 1e-6) << d << " d/dx" << k;
    }
    // The screen counts the offset: above the pruning fraction at once.
    EXPECT_GE(set.Screen(at), d + 0.5 * sigma);
    const constraints::RowEval es = screened.Evaluate(0, &at, true);
    EXPECT_EQ(es.value, e.value) << d;
    if (es.value > kFootTolerance) {
      EXPECT_EQ(es.gradient, e.gradient) << d;
    }
  }
  // Pruned at twice the tolerance (rows from a screen of 2 mm): on the
  // surface the screen is the sagitta, 1.25 mm, no row; 2 mm off, a row.
  EXPECT_EQ(constraints::FootSet(*p.solid, path, kFootRadius,
                                 2.0 * kFootTolerance, true)
                .num_rows(),
            0);
  path.row(1) = ((R + 0.002) * n + Vec3(0.0, 0.0, 0.6)).transpose();
  EXPECT_EQ(constraints::FootSet(*p.solid, path, kFootRadius,
                                 2.0 * kFootTolerance, true)
                .num_rows(),
            1);
  // On the surface (feasibility on_surface: the face rows hold the offset)
  // the screen is the shape's alone.
  const constraints::FootSet on_surface(
      *p.solid, path, kFootRadius, 2.0 * kFootTolerance, true, nullptr, false);
  EXPECT_EQ(on_surface.num_rows(), 0);
}

// A cylinder of radius 0.5 m < 0.625 m: every footprint, the start among
// them, is forbidden, and the result says so.
TEST(FootSet, AForbiddenStartMakesTheProblemInfeasible) {
  nlohmann::json j = testing::CylinderProblemJson(0.5, 0.5, 0.3, 5);
  j["robot"] = {{"step_max", 0.5},
                {"foot_radius", kFootRadius},
                {"foot_tolerance", kFootTolerance}};
  const Problem p = ParseProblem(j);
  for (const char* solver : {"ipopt", "ceres"}) {
    const SolveResult res = testing::SolveWith(solver, p);
    EXPECT_EQ(res.status, SolveStatus::kInfeasible) << solver;
    const std::string reason = RobotViolation(*p.robot, *res.metrics.robot);
    EXPECT_NE(reason.find("the start is a forbidden footprint"),
              std::string::npos)
        << reason;
    EXPECT_LT(res.metrics.robot->start_foot_margin, 0.0);
  }
}

// IEA-15 across the trailing edge (problems/robot/iea15-round-trailing-edge
// .json): a footprint on the blunt trailing edge, where Ceres's path once put
// a foot, its normal along the chord. The loft is one face and flat across the
// edge's thickness, so the curvature there is small, but the disc overhangs
// both sides: FootDeviation is metres (the normal lines from the rim meet the
// blade far up the chord). The screen must not stand below the pruning
// fraction there, else the row is blind to it.
TEST(FootSet, TheScreenSeesADiscOverhangingTheTrailingEdge) {
  const Problem p = LoadProblem(
      testing::SourcePath("problems/robot/iea15-round-trailing-edge.json"));
  const Vec3 edge(-0.029677265003857659, 2.8887297445218194,
                  60.620154373665201);
  const double deviation = FootDeviation(*p.solid, edge, kFootRadius);
  EXPECT_GT(deviation, 1.0);
  Path path(3, 3);
  path.row(0) = p.start.transpose();
  path.row(1) = edge.transpose();
  path.row(2) = p.goal.transpose();
  const constraints::FootSet screened(*p.solid, path, kFootRadius,
                                      kFootTolerance);
  EXPECT_GE(screened.Screen(edge),
            constraints::kFootPruneFraction * kFootTolerance);
  const constraints::RowEval e = screened.Evaluate(0, &edge, true);
  EXPECT_GT(e.value, kFootTolerance);
  EXPECT_GT(e.gradient.norm(), 0.0);
  // Ipopt's pruned set gives it a row.
  const constraints::FootSet pruned(*p.solid, path, kFootRadius, kFootTolerance,
                                    true);
  EXPECT_EQ(pruned.num_rows(), 1);
}

}  // namespace
}  // namespace bladepath
