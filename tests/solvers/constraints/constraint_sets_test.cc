// The robot's constraint sets (solvers/constraints/): derivatives against
// finite differences, PathNlp's assembly of their rows, and solves where a
// set binds with a hand-checked answer.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "problems/robot_metrics.h"
#include "solvers/constraints/clearance.h"
#include "solvers/constraints/reach.h"
#include "solvers/constraints/robot_sets.h"
#include "solvers/ipopt/path_nlp.h"
#include "tests/solvers/constraints/row_differences.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using constraints::ConstraintSet;
using constraints::RowEval;
using constraints::Vec6;

// Central differences of a row's value and gradient at `points`.
void ExpectDerivatives(const ConstraintSet& set, int row, const Vec3* points,
                       double tol) {
  const int n = 3 * set.span();
  const RowEval e = set.Evaluate(row, points, true);
  const double h = 1e-6;
  for (int k = 0; k < n; ++k) {
    Vec3 plus[2] = {points[0], set.span() > 1 ? points[1] : points[0]};
    Vec3 minus[2] = {plus[0], plus[1]};
    plus[k / 3][k % 3] += h;
    minus[k / 3][k % 3] -= h;
    const RowEval ep = set.Evaluate(row, plus, true);
    const RowEval em = set.Evaluate(row, minus, true);
    EXPECT_NEAR(e.gradient[k], (ep.value - em.value) / (2 * h), tol)
        << set.name() << " row " << row << " d/dx" << k;
    for (int j = 0; j < n; ++j) {
      EXPECT_NEAR(e.hessian(j, k), (ep.gradient[j] - em.gradient[j]) / (2 * h),
                  tol)
          << set.name() << " row " << row << " H(" << j << "," << k << ")";
    }
  }
  EXPECT_TRUE(e.hessian.isApprox(e.hessian.transpose(), 1e-14));
}

Problem Cylinder(double dtheta, int n, const nlohmann::json& robot) {
  nlohmann::json j = testing::CylinderProblemJson(1.0, dtheta, 0.0, n);
  j["robot"] = robot;
  return ParseProblem(j);
}

TEST(ConstraintSets, ReachDerivativesMatchFiniteDifferences) {
  const constraints::ReachSet set(5, 0.2, 0.05);
  const Vec3 p[2] = {Vec3(0.1, -0.3, 0.7), Vec3(0.25, -0.2, 0.61)};
  ExpectDerivatives(set, 2, p, 1e-6);
  EXPECT_DOUBLE_EQ(set.Evaluate(2, p, false).value,
                   (p[1] - p[0]).squaredNorm() / 0.04);
  EXPECT_DOUBLE_EQ(set.lower(0), 0.0625);
  EXPECT_EQ(set.upper(0), 1.0);
  EXPECT_EQ(set.num_rows(), 4);
}

// Central differences of an exact clearance row's value (a Gauss-Newton
// row: no Hessian to check). The value is a branch and bound's, converged to
// 1e-13 m, so the step is wider than ExpectDerivatives'.
void ExpectClearanceGradient(const ConstraintSet& set, int row,
                             const Vec3* points) {
  EXPECT_TRUE(set.Evaluate(row, points, true).hessian.isZero());
  // The gradient is taken at the deepest sample, within the branch and
  // bound's last width of t*: to about 1e-6.
  testing::ExpectRowGradient(set, row, points, 1e-5, 1e-6);
}

// Ipopt's form of the clearance set (pruned, every step kept): exact values
// and gradients (Ceres's stops at the clearance, where its penalty is zero).
constraints::ClearanceSet ExactClearance(const Solid& solid, const Path& path,
                                         double clearance) {
  const std::vector<int> all(path.rows() - 1, 1);
  return constraints::ClearanceSet(solid, path, clearance, true, &all);
}

TEST(ConstraintSets, ClearanceDerivativesMatchFiniteDifferences) {
  // Unit cylinder (quadric faces: the exact rows), chords inside it.
  const Problem p = Cylinder(0.8, 4,
                             {{"step_max", 1.0},
                              {"foot_radius", 0.05},
                              {"foot_tolerance", 0.002},
                              {"clearance", 0.02}});
  Path path(4, 3);
  path << 1.0, 0.0, 0.5, 0.8, 0.5, 0.55, 0.4, 0.85, 0.6, 0.0, 1.0, 0.5;
  const constraints::ClearanceSet set = ExactClearance(*p.solid, path, 0.02);
  ASSERT_TRUE(set.exact());
  ASSERT_EQ(set.num_rows(), 3);
  for (int row = 0; row < set.num_rows(); ++row) {
    const int i = set.first_waypoint(row);
    EXPECT_EQ(i, row);
    const Vec3 pts[2] = {path.row(i).transpose(), path.row(i + 1).transpose()};
    ExpectClearanceGradient(set, row, pts);
    // The row is the metric's chord depth less the clearance.
    EXPECT_EQ(set.Evaluate(row, pts, false).value,
              SegmentDepth(*p.solid, pts[0], pts[1]) - 0.02);
    // Ceres's form: an upper bound of it, within the clearance or equal.
    const constraints::ClearanceSet ceres(*p.solid, path, 0.02);
    const double v = ceres.Evaluate(row, pts, false).value;
    EXPECT_GE(v, set.Evaluate(row, pts, false).value);
    EXPECT_TRUE(v <= 0.0 || v == set.Evaluate(row, pts, false).value);
  }
  // The middle chord's closest approach to the axis lies between its ends:
  // its depth is 1 minus |a x b|_z / |b - a|_xy there.
  const Vec3 a = path.row(1).transpose(), b = path.row(2).transpose();
  const double closest =
      std::abs(a.x() * b.y() - a.y() * b.x()) / (b - a).head<2>().norm();
  const Vec3 pts[2] = {a, b};
  EXPECT_NEAR(set.Evaluate(1, pts, false).value, 1.0 - closest - 0.02, 1e-12);
}

// Across the cylinder's top edge, from the side s below the rim to the cap s
// in from it (y = 0): side distance t s and cap distance s (1 - t) meet at
// t = 1/2, depth s / 2. Moving either end by e along -x or -z deepens it by
// e / 4 (the meeting point moves: a hand-derived closed form), so the
// gradient is -1/4 in x and z at both ends, the envelope theorem's average
// of the two faces' gradients.
TEST(ConstraintSets, ClearanceAcrossAnEdgeAveragesTheTwoFaces) {
  const Problem p = ParseProblem(nlohmann::json{
      {"name", "edge"},
      {"solid",
       {{"type", "cylinder"}, {"radius", 1.0}, {"z_min", 0.0}, {"z_max", 1.0}}},
      {"start", {1.0, 0.0, 0.5}},
      {"goal", {0.0, 1.0, 1.0}},
      {"waypoints", 3},
      {"feasibility", "outside"},
      {"robot",
       {{"step_max", 1.0},
        {"foot_radius", 0.01},
        {"foot_tolerance", 0.002},
        {"clearance", 0.02}}}});
  const double s = 0.04;
  Path path(3, 3);
  path << 1.0, 0.0, 1.0 - s, 1.0 - s, 0.0, 1.0, 0.0, 0.5, 1.0;
  const constraints::ClearanceSet set = ExactClearance(*p.solid, path, 0.02);
  ASSERT_TRUE(set.exact());
  const Vec3 pts[2] = {path.row(0).transpose(), path.row(1).transpose()};
  const RowEval e = set.Evaluate(0, pts, true);
  EXPECT_NEAR(e.value, s / 2 - 0.02, 1e-12);
  Vec6 expected;
  expected << -0.25, 0.0, -0.25, -0.25, 0.0, -0.25;
  EXPECT_LT((e.gradient - expected).norm(), 1e-6) << e.gradient.transpose();
  ExpectClearanceGradient(set, 0, pts);
}

TEST(ConstraintSets, PruningDropsShallowStepsAndKeepsEarlierRows) {
  const Problem p = Cylinder(0.8, 3,
                             {{"step_max", 2.0},
                              {"foot_radius", 0.05},
                              {"foot_tolerance", 0.002},
                              {"clearance", 0.02}});
  // A 0.2 rad chord (sagitta 0.005 m) and a 1.3 rad one (0.2 m).
  Path path(3, 3);
  path << 1.0, 0.0, 0.5, std::cos(0.2), std::sin(0.2), 0.5, std::cos(1.5),
      std::sin(1.5), 0.5;
  const constraints::ClearanceSet all(*p.solid, path, 0.02);
  const constraints::ClearanceSet pruned(*p.solid, path, 0.02, true);
  EXPECT_EQ(all.num_rows(), 2);
  ASSERT_EQ(pruned.num_rows(), 1);
  EXPECT_EQ(pruned.first_waypoint(0), 1);
  EXPECT_EQ(pruned.choices(), (std::vector<int>{-1, 1}));
  const std::vector<int> keep = all.choices();
  EXPECT_EQ(
      constraints::ClearanceSet(*p.solid, path, 0.02, true, &keep).num_rows(),
      2);
}

TEST(ConstraintSets, PathNlpAssemblesTheSetsRows) {
  const Problem p = Cylinder(0.8, 5,
                             {{"step_max", 0.3},
                              {"step_min", 0.1},
                              {"foot_radius", 0.05},
                              {"foot_tolerance", 0.002},
                              {"clearance", 0.02}});
  Path path = StraightLinePath(p);
  path(2, 0) += 0.1;
  path(1, 2) += 0.05;
  const constraints::ConstraintList sets = constraints::RobotSets(p, path);
  // Reach (4 steps), feet (3 free footprints), clearance (4 steps).
  ASSERT_EQ(sets.size(), 3u);
  const ipopt::PathNlp nlp(p.start, p.goal, 5, sets);
  const int n = nlp.num_variables();
  const int m = nlp.num_constraints();
  ASSERT_EQ(m, 4 + 3 + 4);
  std::vector<double> x(path.data() + 3, path.data() + 3 + n);
  // Jacobian against central differences of Constraints.
  std::vector<int> jr(nlp.jacobian_nnz()), jc(nlp.jacobian_nnz());
  std::vector<double> jv(nlp.jacobian_nnz());
  nlp.JacobianStructure(jr.data(), jc.data());
  nlp.JacobianValues(x.data(), jv.data());
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(m, n);
  for (size_t e = 0; e < jv.size(); ++e) jac(jr[e], jc[e]) += jv[e];
  const double h = 1e-6;
  std::vector<double> gp(m), gm(m), lambda(m);
  for (int k = 0; k < n; ++k) {
    std::vector<double> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    nlp.Constraints(xp.data(), gp.data());
    nlp.Constraints(xm.data(), gm.data());
    for (int r = 0; r < m; ++r) {
      EXPECT_NEAR(jac(r, k), (gp[r] - gm[r]) / (2 * h), 1e-6) << r << "," << k;
    }
  }
  // Hessian of the Lagrangian against differences of the Jacobian.
  // The foot rows (4..6) and the exact clearance rows (7..10) leave their
  // Hessian out (foot.h, clearance.h): no multiplier.
  for (int r = 0; r < m; ++r) lambda[r] = r >= 4 ? 0.0 : 0.3 + 0.1 * r;
  std::vector<int> hr(nlp.hessian_nnz()), hc(nlp.hessian_nnz());
  std::vector<double> hv(nlp.hessian_nnz());
  nlp.HessianStructure(hr.data(), hc.data());
  nlp.HessianValues(x.data(), 0.7, lambda.data(), hv.data());
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(n, n);
  for (size_t e = 0; e < hv.size(); ++e) {
    ASSERT_GE(hr[e], hc[e]);  // lower triangle
    hess(hr[e], hc[e]) += hv[e];
    if (hr[e] != hc[e]) hess(hc[e], hr[e]) += hv[e];
  }
  auto lagrangian_gradient = [&](const std::vector<double>& xx) {
    std::vector<double> g(n), v(jv.size());
    nlp.Gradient(xx.data(), g.data());
    nlp.JacobianValues(xx.data(), v.data());
    Eigen::VectorXd out = 0.7 * Eigen::Map<Eigen::VectorXd>(g.data(), n);
    for (size_t e = 0; e < v.size(); ++e) out[jc[e]] += lambda[jr[e]] * v[e];
    return out;
  };
  for (int k = 0; k < n; ++k) {
    std::vector<double> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    const Eigen::VectorXd col =
        (lagrangian_gradient(xp) - lagrangian_gradient(xm)) / (2 * h);
    for (int j = 0; j < n; ++j) {
      EXPECT_NEAR(hess(j, k), col[j], 1e-5) << j << "," << k;
    }
  }
}

// Round a unit cylinder by 120 degrees in one free waypoint, clearance c.
// By symmetry P_1 = rho (cos 60, sin 60, z0). The chord from the start to
// P_1 comes closest to the axis at rho (sqrt 3 / 2) / sqrt(rho^2 - rho + 1)
// (inside the chord for these rho), and the exact rows hold its depth, 1
// minus that, to c: 3 rho^2 / 4 = k (rho^2 - rho + 1), k = (1 - c)^2, the
// root above 1 (the energy 2 (1 + rho^2 - rho) grows with rho).
TEST(ConstraintSets, ClearanceBindsAtTheChordsClosestApproach) {
  const double c = 0.05;
  const Problem p = Cylinder(2.0 * M_PI / 3.0, 3,
                             {{"step_max", 2.0},
                              {"foot_radius", 0.05},
                              {"foot_tolerance", 1.0},
                              {"clearance", c}});
  const double k = (1.0 - c) * (1.0 - c);
  const double qa = 0.75 - k;  // qa rho^2 + k rho - k = 0
  const double rho = (-k + std::sqrt(k * k + 4.0 * qa * k)) / (2.0 * qa);
  ASSERT_GT(rho, 1.0);
  const Vec3 expected(rho * 0.5, rho * std::sqrt(3.0) / 2.0, 0.5);
  const double energy = 2.0 * (1.0 + rho * rho - rho);
  for (const char* solver : {"ipopt", "ceres"}) {
    const SolveResult res = testing::SolveWith(solver, p);
    ASSERT_EQ(res.waypoints.rows(), 3);
    EXPECT_TRUE(IsSuccess(res.status))
        << solver << " " << StatusName(res.status);
    EXPECT_LT((res.waypoints.row(1).transpose() - expected).norm(), 1e-6)
        << solver << " " << res.waypoints.row(1);
    EXPECT_NEAR(res.metrics.energy, energy, 1e-7) << solver;
    EXPECT_LE(res.metrics.robot->max_segment_depth, c + 1e-9) << solver;
  }
}

// Up a unit cylinder's side along a straight generator, 1 m in three steps
// of at least 0.5 m. Every path has E = sum s_i^2 >= 3 (0.5)^2 = 0.75, with
// equality iff every step is 0.5 m, which a zigzag achieves.
TEST(ConstraintSets, StepMinForcesEqualStepsOfItsLength) {
  nlohmann::json j = testing::CylinderProblemJson(1.0, 0.0, 1.0, 4);
  j["robot"] = {{"step_max", 1.0},
                {"step_min", 0.5},
                {"foot_radius", 0.05},
                {"foot_tolerance", 0.002}};
  const Problem p = ParseProblem(j);
  Path init(4, 3);
  // A zigzag on the side (the feet must touch it: a footprint off the
  // surface deviates by its distance), 0.25 rad either way.
  init << 1.0, 0.0, 0.5, std::cos(0.25), std::sin(0.25), 0.83, std::cos(0.25),
      -std::sin(0.25), 1.17, 1.0, 0.0, 1.5;
  // Ipopt only: Ceres ends on the straight line of equal 1/3 m steps
  // (docs/robot.md, what falls short).
  for (const char* solver : {"ipopt"}) {
    const SolveResult res = testing::SolveWith(solver, p, {}, init);
    EXPECT_TRUE(IsSuccess(res.status))
        << solver << " " << StatusName(res.status);
    EXPECT_NEAR(res.metrics.energy, 0.75, 1e-8) << solver;
    EXPECT_NEAR(res.metrics.robot->min_step, 0.5, 1e-8) << solver;
    EXPECT_NEAR(res.metrics.robot->max_step, 0.5, 1e-8) << solver;
  }
}

// Two steps cannot span 1 m with step_max 0.4 m: no solver may claim it.
TEST(ConstraintSets, AnUnreachableGoalIsInfeasible) {
  nlohmann::json j = testing::CylinderProblemJson(1.0, 0.0, 1.0, 3);
  j["robot"] = {
      {"step_max", 0.4}, {"foot_radius", 0.05}, {"foot_tolerance", 0.002}};
  const Problem p = ParseProblem(j);
  for (const char* solver : {"ipopt", "ceres"}) {
    const SolveResult res = testing::SolveWith(solver, p);
    EXPECT_FALSE(IsSuccess(res.status)) << solver;
    EXPECT_GT(res.metrics.robot->max_step, 0.4) << solver;
  }
}

TEST(ConstraintSets, NnSaRefusesARobotNamingTheField) {
  const Problem p =
      LoadProblem(testing::SourcePath("problems/robot/root.json"));
  try {
    testing::SolveWith("nn_sa", p);
    FAIL() << "nn_sa solved a robot problem";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "robot");
  }
}

// PathNlp's rows on the pooled workers (a robot problem's Ipopt): the same
// values, Jacobian and Hessian as one thread, call after call (the sets'
// per-row caches see the same calls). Two NLPs over sets of their own.
TEST(ConstraintSets, PathNlpOnWorkersGivesTheSameBits) {
  const int n_waypoints = 40;
  const Problem p = Cylinder(0.8, n_waypoints,
                             {{"step_max", 0.3},
                              {"foot_radius", 0.05},
                              {"foot_tolerance", 0.002},
                              {"clearance", 0.02}});
  Path path = StraightLinePath(p);
  for (int i = 1; i + 1 < n_waypoints; ++i) path(i, 0) += 0.01 * (i % 3);
  const ipopt::PathNlp serial(p.start, p.goal, n_waypoints,
                              constraints::RobotSets(p, path), false);
  const ipopt::PathNlp pooled(p.start, p.goal, n_waypoints,
                              constraints::RobotSets(p, path), true);
  const int n = serial.num_variables(), m = serial.num_constraints();
  ASSERT_EQ(pooled.num_constraints(), m);
  ASSERT_GT(m, 16);  // enough rows for two workers
  std::vector<double> x(path.data() + 3, path.data() + 3 + n);
  std::vector<double> lambda(m);
  for (int r = 0; r < m; ++r) lambda[r] = r % 4 == 0 ? 0.0 : 0.1 * (r % 7);
  for (int call = 0; call < 3; ++call) {
    for (int k = 0; k < n; k += 5) x[k] += 1e-3 * (call + 1);
    std::vector<double> g[2], jac[2], hess[2];
    int k = 0;
    for (const ipopt::PathNlp* nlp : {&serial, &pooled}) {
      g[k].resize(m);
      jac[k].resize(nlp->jacobian_nnz());
      hess[k].resize(nlp->hessian_nnz());
      nlp->Constraints(x.data(), g[k].data());
      nlp->JacobianValues(x.data(), jac[k].data());
      nlp->HessianValues(x.data(), 0.7, lambda.data(), hess[k].data());
      ++k;
    }
    EXPECT_EQ(g[0], g[1]) << "call " << call;
    EXPECT_EQ(jac[0], jac[1]) << "call " << call;
    EXPECT_EQ(hess[0], hess[1]) << "call " << call;
  }
}

}  // namespace
}  // namespace bladepath
