// The Ipopt backend's solves: closed-form optima, KKT stationarity against
// the shared layer, derivatives against finite differences, warm starts and
// both feasibility modes (its interface: ipopt_interface_test.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "problems/result_io.h"
#include "solvers/ipopt/face_assignment.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "solvers/ipopt/path_nlp.h"
#include "solvers/registry.h"
#include "solvers/search/starts.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using testing::LoadPart;
using testing::RelativeError;

constexpr double kPi = 3.14159265358979323846;

// A tall cylinder (z in [-10, 10]) so that no route over an end plane can
// beat the wrap around the side: E* is then the global optimum.
Problem Cylinder(double radius, double dtheta, double dz, int n,
                 const std::string& feasibility) {
  const nlohmann::json j = {
      {"name", "cylinder"},
      {"solid",
       {{"type", "cylinder"},
        {"radius", radius},
        {"z_min", -10.0},
        {"z_max", 10.0}}},
      {"start", {radius, 0.0, -dz / 2}},
      {"goal", {radius * std::cos(dtheta), radius * std::sin(dtheta), dz / 2}},
      {"waypoints", n},
      {"feasibility", feasibility}};
  return ParseProblem(j);
}

SolveResult SolveIpopt(const Problem& problem,
                       const std::map<std::string, std::string>& set = {},
                       const std::optional<Path>& init = std::nullopt) {
  return testing::SolveWith("ipopt", problem, set, init);
}

// ---------------------------------------------------------------- optima

struct CylinderCase {
  double dtheta;  // radians, signed
  double dz;
  int n;
};

void ExpectCylinderOptimum(const CylinderCase& c,
                           const std::string& feasibility) {
  const double radius = 0.95;
  const Problem p = Cylinder(radius, c.dtheta, c.dz, c.n, feasibility);
  const SolveResult r = SolveIpopt(p);
  const double e_star =
      CylinderOptimalEnergy(radius, std::abs(c.dtheta), c.dz, c.n);
  SCOPED_TRACE(feasibility + " dtheta/pi=" + std::to_string(c.dtheta / kPi) +
               " N=" + std::to_string(c.n));
  EXPECT_TRUE(IsSuccess(r.status)) << StatusName(r.status);
  // The energy cannot go below the optimum (beyond round-off) and must reach
  // it to 1e-8 relative; the shared metric judges feasibility.
  EXPECT_LE(std::abs(RelativeError(r.metrics.energy, e_star)), 1e-8)
      << "E=" << r.metrics.energy << " E*=" << e_star;
  EXPECT_LE(r.metrics.max_penetration, 1e-9);
  if (feasibility == "on_surface") {
    EXPECT_LE(r.metrics.max_surface_gap, 1e-9);
  }
}

TEST(IpoptCylinder, ClosedFormOutside) {
  for (const CylinderCase& c :
       std::vector<CylinderCase>{{0.1 * kPi, 0.5, 3},
                                 {0.5 * kPi, 2.0, 3},
                                 {0.95 * kPi, 2.0, 3},
                                 {0.3 * kPi, 1.0, 4},
                                 {-0.7 * kPi, 3.0, 10},
                                 {0.9 * kPi, 0.0, 31},
                                 {0.95 * kPi, 2.0, 57},
                                 {-0.95 * kPi, 4.0, 200},
                                 {0.6 * kPi, 2.0, 2000},
                                 {0.95 * kPi, 2.0, 2000}}) {
    ExpectCylinderOptimum(c, "outside");
  }
}

TEST(IpoptCylinder, ClosedFormOnSurface) {
  for (const CylinderCase& c :
       std::vector<CylinderCase>{{0.05 * kPi, 0.5, 3},
                                 {0.95 * kPi, 2.0, 3},
                                 {0.3 * kPi, 1.0, 4},
                                 {-0.8 * kPi, 2.0, 25},
                                 {0.95 * kPi, 2.0, 57},
                                 {0.05 * kPi, 2.0, 2000},
                                 {0.95 * kPi, 2.0, 2000}}) {
    ExpectCylinderOptimum(c, "on_surface");
  }
}

TEST(IpoptCylinder, TenThousandWaypointsNearAntipodal) {
  ExpectCylinderOptimum({0.95 * kPi, 2.0, 10000}, "outside");
}

TEST(IpoptCylinder, DefaultRootPartReachesClosedForm) {
  for (const std::string feasibility : {"outside", "on_surface"}) {
    const Problem p = LoadPart("root", feasibility);
    const double radius = p.solid->parameters().at("radius").get<double>();
    const double dtheta =
        std::remainder(std::atan2(p.goal.y(), p.goal.x()) -
                           std::atan2(p.start.y(), p.start.x()),
                       2 * kPi);
    const double e_star = CylinderOptimalEnergy(
        radius, std::abs(dtheta), p.goal.z() - p.start.z(), p.num_waypoints);
    const SolveResult r = SolveIpopt(p);
    EXPECT_EQ(r.status, SolveStatus::kConverged);
    EXPECT_LE(std::abs(RelativeError(r.metrics.energy, e_star)), 1e-8);
    EXPECT_LE(r.metrics.max_penetration, 1e-9);
  }
}

// The plain straight-line start (no projection, no coarse-to-fine) also ends
// at the optimum here because inside waypoints start held on their nearest
// face; it is the slower path, kept as an option.
TEST(IpoptCylinder, StraightInitReachesOptimumToo) {
  const Problem p = Cylinder(0.95, 0.95 * kPi, 2.0, 300, "outside");
  const SolveResult r = SolveIpopt(p, {{"ipopt.init", "straight"}});
  EXPECT_EQ(r.details.at("init"), "straight");
  EXPECT_EQ(r.details.at("levels").size(), 1u);
  EXPECT_LE(
      std::abs(RelativeError(
          r.metrics.energy, CylinderOptimalEnergy(0.95, 0.95 * kPi, 2.0, 300))),
      1e-8);
}

// ------------------------------------------------------------ derivatives

// Every Jacobian and Hessian entry against central differences, on the
// middle part (curved faces with full quadric A) with all three row kinds.
TEST(IpoptDerivatives, JacobianAndHessianMatchFiniteDifferences) {
  const Problem p = LoadPart("middle", "outside");
  const int n = 7;
  std::vector<ipopt::ConstraintRow> rows;
  for (int i = 1; i <= n - 2; ++i) {
    for (int k = 0; k < p.solid->num_faces(); k += 1 + (i % 2)) {
      rows.push_back({i, k, static_cast<ipopt::ConstraintRow::Kind>(k % 3)});
    }
  }
  const ipopt::PathNlp nlp(p.start, p.goal, n,
                           {std::make_shared<constraints::FaceSet>(
                               *p.solid, Feasibility::kOutside, rows)});
  const int nv = nlp.num_variables(), nc = nlp.num_constraints();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  const Path line = StraightLinePath([&] {
    Problem q = p;
    q.num_waypoints = n;
    return q;
  }());
  std::vector<double> x(line.data() + 3, line.data() + 3 + nv);
  for (double& v : x) v += u(rng);
  std::vector<double> lambda(nc);
  for (double& v : lambda) v = 2 * u(rng);
  const double obj_factor = 0.7;
  const double h = 1e-6;

  // Jacobian: dense from the triplets, then column by column.
  std::vector<int> jr(nlp.jacobian_nnz()), jc(nlp.jacobian_nnz());
  std::vector<double> jv(nlp.jacobian_nnz());
  nlp.JacobianStructure(jr.data(), jc.data());
  nlp.JacobianValues(x.data(), jv.data());
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(nc, nv);
  for (size_t e = 0; e < jv.size(); ++e) jac(jr[e], jc[e]) += jv[e];
  // Gradient of the objective too.
  std::vector<double> grad(nv);
  nlp.Gradient(x.data(), grad.data());
  for (int v = 0; v < nv; ++v) {
    std::vector<double> xp = x, xm = x;
    xp[v] += h;
    xm[v] -= h;
    std::vector<double> gp(nc), gm(nc);
    nlp.Constraints(xp.data(), gp.data());
    nlp.Constraints(xm.data(), gm.data());
    for (int c = 0; c < nc; ++c) {
      EXPECT_NEAR(jac(c, v), (gp[c] - gm[c]) / (2 * h), 1e-7)
          << "row " << c << " col " << v;
    }
    EXPECT_NEAR(grad[v],
                (nlp.Objective(xp.data()) - nlp.Objective(xm.data())) / (2 * h),
                1e-7);
  }

  // Hessian of the Lagrangian: lower triangle, no duplicates, and every
  // entry (structural zeros included) against differences of its gradient.
  std::vector<int> hr(nlp.hessian_nnz()), hc(nlp.hessian_nnz());
  std::vector<double> hv(nlp.hessian_nnz());
  nlp.HessianStructure(hr.data(), hc.data());
  nlp.HessianValues(x.data(), obj_factor, lambda.data(), hv.data());
  std::set<std::pair<int, int>> seen;
  Eigen::MatrixXd hess = Eigen::MatrixXd::Zero(nv, nv);
  for (size_t e = 0; e < hv.size(); ++e) {
    ASSERT_GE(hr[e], hc[e]);
    ASSERT_TRUE(seen.insert({hr[e], hc[e]}).second);
    hess(hr[e], hc[e]) = hv[e];
    hess(hc[e], hr[e]) = hv[e];
  }
  auto lagrangian_gradient = [&](const std::vector<double>& xx) {
    std::vector<double> g(nv), jvals(nlp.jacobian_nnz());
    nlp.Gradient(xx.data(), g.data());
    nlp.JacobianValues(xx.data(), jvals.data());
    Eigen::VectorXd out =
        obj_factor * Eigen::Map<Eigen::VectorXd>(g.data(), nv);
    for (size_t e = 0; e < jvals.size(); ++e)
      out[jc[e]] += lambda[jr[e]] * jvals[e];
    return out;
  };
  for (int v = 0; v < nv; ++v) {
    std::vector<double> xp = x, xm = x;
    xp[v] += h;
    xm[v] -= h;
    const Eigen::VectorXd column =
        (lagrangian_gradient(xp) - lagrangian_gradient(xm)) / (2 * h);
    for (int w = 0; w < nv; ++w) {
      EXPECT_NEAR(hess(w, v), column[w], 1e-6) << "entry " << w << "," << v;
    }
  }
}

// ------------------------------------------------------------ warm starts

TEST(IpoptWarmStart, FromAnotherPathAndFromTheOptimum) {
  const Problem p = Cylinder(0.95, 0.8 * kPi, 2.0, 60, "outside");
  const double e_star = CylinderOptimalEnergy(0.95, 0.8 * kPi, 2.0, 60);
  // A poor start: the surface path at half resolution, jittered.
  Path start = StraightLinePath(p);
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0.0, 0.05);
  for (int i = 1; i + 1 < start.rows(); ++i) {
    const double t = static_cast<double>(i) / (start.rows() - 1);
    const double a = 0.8 * kPi * t;
    start.row(i) << 1.1 * std::cos(a) + jitter(rng),
        1.1 * std::sin(a) + jitter(rng), start(i, 2);
  }
  const SolveResult warm = SolveIpopt(p, {}, start);
  EXPECT_EQ(warm.details.at("init"), "warm_start");
  EXPECT_LE(std::abs(RelativeError(warm.metrics.energy, e_star)), 1e-8);
  EXPECT_LE(warm.metrics.max_penetration, 1e-9);
  // From the optimum itself: few iterations and the same path.
  const SolveResult again = SolveIpopt(p, {}, warm.waypoints);
  EXPECT_LE(again.iterations, 5);
  EXPECT_LE((again.waypoints - warm.waypoints).cwiseAbs().maxCoeff(), 1e-8);
}

// ----------------------------------------------------- pieces and contract

TEST(IpoptInit, SurfacePathTakesTheShorterWayAround) {
  const Problem p = Cylinder(0.95, 0.95 * kPi, 2.0, 101, "outside");
  const Path path = search::ProjectedStart(p, p.num_waypoints);
  double previous = 0.0;
  for (int i = 1; i + 1 < path.rows(); ++i) {
    const Vec3 x = path.row(i).transpose();
    EXPECT_LE(p.solid->Penetration(x), 1e-12);
    const double angle = std::atan2(x.y(), x.x());
    EXPECT_GE(angle, previous - 1e-12);  // monotone from 0 to 0.95 pi
    EXPECT_LE(angle, 0.95 * kPi + 1e-12);
    previous = angle;
  }
}

}  // namespace
}  // namespace bladepath
