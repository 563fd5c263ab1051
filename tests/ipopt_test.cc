// The Ipopt backend: closed-form optima, KKT stationarity against the shared
// layer, derivatives against finite differences, the status mapping, option
// pass-through, warm starts and both feasibility modes.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <coin/IpUtils.hpp>
#include <cstdio>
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

namespace bladepath {
namespace {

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

// Two unit cylinders along z, axes 1 apart, cut by z planes: a lens prism
// with two curved faces meeting at two edges. The path goes from the lens's
// left-most line (on face "b") to its right-most (on face "a"), over an edge.
Problem Lens(int n, const std::string& feasibility) {
  const nlohmann::json j = {{"name", "lens"},
                            {"solid",
                             {{"type", "quadrics"},
                              {"faces",
                               {{{"name", "a"},
                                 {"A", {{-1, 0, 0}, {0, -1, 0}, {0, 0, 0}}},
                                 {"b", {0, 0, 0}},
                                 {"c", 1.0}},
                                {{"name", "b"},
                                 {"A", {{-1, 0, 0}, {0, -1, 0}, {0, 0, 0}}},
                                 {"b", {2, 0, 0}},
                                 {"c", 0.0}},
                                {{"name", "bottom"},
                                 {"A", {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
                                 {"b", {0, 0, 1}},
                                 {"c", 2.0}},
                                {{"name", "top"},
                                 {"A", {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
                                 {"b", {0, 0, -1}},
                                 {"c", 2.0}}}}}},
                            {"start", {0.0, 0.0, -0.5}},
                            {"goal", {1.0, 0.0, 0.5}},
                            {"waypoints", n},
                            {"feasibility", feasibility}};
  return ParseProblem(j);
}

Problem LoadPart(const std::string& name, const std::string& feasibility) {
  Problem p = LoadProblem(std::string(BLADEPATH_SOURCE_DIR) + "/problems/" +
                          name + ".json");
  p.feasibility = feasibility == "outside" ? Feasibility::kOutside
                                           : Feasibility::kOnSurface;
  return p;
}

SolveResult SolveIpopt(const Problem& problem,
                       const std::map<std::string, std::string>& set = {},
                       const std::optional<Path>& init = std::nullopt) {
  const std::unique_ptr<Solver> solver = MakeSolver("ipopt");
  SolveRequest request = BuildRequest(problem, *solver, set);
  request.initial_path = init;
  return solver->Solve(problem, request);
}

double RelativeError(double value, double reference) {
  return (value - reference) / reference;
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

// ---------------------------------------------------------- KKT of a path

// At each free waypoint, the energy gradient must be balanced by the faces
// the waypoint lies on: grad_i E = -sum_k mu_k grad F_k (least squares over
// the active faces, from the shared layer's derivatives). For "outside",
// F_k <= 0 holds the waypoint, so mu_k >= 0 when a single face is active.
struct KktCheck {
  double residual = 0.0;  // worst |grad_i E + sum mu_k grad F_k| / g_max
  double sign = 0.0;      // worst -mu |grad F| / g_max ("outside")
  int worst_waypoint = -1;
};

KktCheck CheckKkt(const Problem& p, const Path& path) {
  const Solid& solid = *p.solid;
  auto energy_gradient = [&](int i) -> Vec3 {
    return 2.0 *
           (2.0 * path.row(i) - path.row(i - 1) - path.row(i + 1)).transpose();
  };
  double g_max = 0.0;
  for (int i = 1; i + 1 < path.rows(); ++i) {
    g_max = std::max(g_max, energy_gradient(i).norm());
  }
  KktCheck check;
  for (int i = 1; i + 1 < path.rows(); ++i) {
    const Vec3 x = path.row(i).transpose();
    const Vec3 g = energy_gradient(i);
    std::vector<Vec3> normals;
    for (int k = 0; k < solid.num_faces(); ++k) {
      const Face& face = solid.face(k);
      const Vec3 grad = face.Gradient(x);
      // Active: within 1e-6 of the part's size. Ipopt leaves a weakly held
      // waypoint (tiny lambda) up to compl_inf_tol / lambda off its face.
      if (std::abs(face.Value(x)) / grad.norm() < 1e-6 * p.Size()) {
        normals.push_back(grad);
      }
    }
    Vec3 residual = g;
    Eigen::VectorXd mu;
    if (!normals.empty()) {
      Eigen::MatrixXd a(3, normals.size());
      for (size_t k = 0; k < normals.size(); ++k) a.col(k) = normals[k];
      mu = a.colPivHouseholderQr().solve(-g);
      residual = g + a * mu;
    }
    if (residual.norm() / g_max > check.residual) {
      check.residual = residual.norm() / g_max;
      check.worst_waypoint = i;
    }
    if (p.feasibility == Feasibility::kOutside && normals.size() == 1) {
      check.sign = std::max(check.sign, -mu[0] * normals[0].norm() / g_max);
    }
  }
  return check;
}

void ExpectKkt(const Problem& p, const Path& path) {
  const KktCheck check = CheckKkt(p, path);
  EXPECT_LE(check.residual, 1e-6) << "waypoint " << check.worst_waypoint;
  EXPECT_LE(check.sign, 1e-6);
}

// The check bites: a slightly perturbed optimum fails it.
TEST(IpoptKkt, CheckRejectsAPerturbedPath) {
  const Problem p = Cylinder(0.95, 0.9 * kPi, 1.5, 40, "on_surface");
  Path path = SolveIpopt(p).waypoints;
  // Slide waypoint 10 along the surface by 1e-3 rad: still on the boundary,
  // no longer stationary.
  const double r = std::hypot(path(10, 0), path(10, 1));
  const double a = std::atan2(path(10, 1), path(10, 0)) + 1e-3;
  path(10, 0) = r * std::cos(a);
  path(10, 1) = r * std::sin(a);
  const KktCheck check = CheckKkt(p, path);
  EXPECT_GT(check.residual, 1e-4);
  EXPECT_GE(check.worst_waypoint, 9);
  EXPECT_LE(check.worst_waypoint, 11);
}

TEST(IpoptKkt, CylinderPathIsStationary) {
  for (const std::string feasibility : {"outside", "on_surface"}) {
    const Problem p = Cylinder(0.95, 0.9 * kPi, 1.5, 40, feasibility);
    const SolveResult r = SolveIpopt(p);
    ExpectKkt(p, r.waypoints);
  }
}

TEST(IpoptKkt, DefaultPartsAreStationary) {
  for (const std::string part : {"root", "middle", "tip"}) {
    for (const std::string feasibility : {"outside", "on_surface"}) {
      SCOPED_TRACE(part + " " + feasibility);
      const Problem p = LoadPart(part, feasibility);
      const SolveResult r = SolveIpopt(p);
      EXPECT_EQ(r.status, SolveStatus::kConverged);
      EXPECT_LE(r.metrics.max_penetration, 1e-9);
      if (feasibility == "on_surface") {
        EXPECT_LE(r.metrics.max_surface_gap, 1e-9);
      }
      ExpectKkt(p, r.waypoints);
    }
  }
}

// ------------------------------------------------------------- two faces

// The lens's start and goal are "antipodal": the straight line runs through
// the middle, its projection splits across the solid and a cut straight
// through it is a local minimum (only waypoints are constrained). The
// default must find the wrap over an edge, which an explicit warm start over
// the top edge confirms.
TEST(IpoptTwoFaces, LensPathWrapsOverTheEdgeAndIsStationary) {
  for (const std::string feasibility : {"outside", "on_surface"}) {
    SCOPED_TRACE(feasibility);
    const Problem p = Lens(41, feasibility);
    const SolveResult r = SolveIpopt(p);
    EXPECT_EQ(r.status, SolveStatus::kConverged);
    EXPECT_LE(r.metrics.max_penetration, 1e-9);
    if (feasibility == "on_surface") {
      EXPECT_LE(r.metrics.max_surface_gap, 1e-9);
    }
    EXPECT_GT(r.details.at("starts").get<int>(), 1);
    // Waypoints on both curved faces: the path crossed the edge.
    const nlohmann::json& per_face = r.details.at("waypoints_per_face");
    EXPECT_GT(per_face.at("a").get<int>(), 0);
    EXPECT_GT(per_face.at("b").get<int>(), 0);
    ExpectKkt(p, r.waypoints);

    Path over_top(p.num_waypoints, 3);
    for (int i = 0; i < p.num_waypoints; ++i) {
      const double t = static_cast<double>(i) / (p.num_waypoints - 1);
      const double s2 = 2 * t;
      const double z = -0.5 + t;
      if (s2 <= 1) {
        const double angle = kPi - s2 * kPi / 3;  // on face b, centre (1,0)
        over_top.row(i) << 1 + std::cos(angle), std::sin(angle), z;
      } else {
        const double angle = (2 - s2) * kPi / 3;  // on face a, centre (0,0)
        over_top.row(i) << std::cos(angle), std::sin(angle), z;
      }
    }
    over_top.row(0) = p.start.transpose();
    over_top.row(p.num_waypoints - 1) = p.goal.transpose();
    const SolveResult warm = SolveIpopt(p, {}, over_top);
    EXPECT_LE(std::abs(RelativeError(r.metrics.energy, warm.metrics.energy)),
              1e-9);
    // The plain straight-line start stays in the cut: far worse...
    const SolveResult straight =
        SolveIpopt(p, {{"ipopt.init", "straight"},
                       {"ipopt.cut_search", "false"},
                       {"ipopt.discrete_start", "false"},
                       {"ipopt.detour_start", "false"}});
    EXPECT_GT(straight.metrics.energy, 2 * r.metrics.energy);
    // ...and the shared discrete program finds the wrap from there too (the
    // cut search then settles how many waypoints lie on each face).
    const SolveResult rescued = SolveIpopt(p, {{"ipopt.init", "straight"}});
    EXPECT_TRUE(rescued.details.at("discrete_start").at("won").get<bool>());
    EXPECT_LE(std::abs(RelativeError(rescued.metrics.energy, r.metrics.energy)),
              1e-9);
  }
}

// The middle part: the optimum must not depend on the start.
TEST(IpoptTwoFaces, MiddlePartSameOptimumFromEveryStart) {
  for (const std::string feasibility : {"outside", "on_surface"}) {
    SCOPED_TRACE(feasibility);
    const Problem p = LoadPart("middle", feasibility);
    const SolveResult surface = SolveIpopt(p);
    const SolveResult straight = SolveIpopt(p, {{"ipopt.init", "straight"}});
    const SolveResult no_levels =
        SolveIpopt(p, {{"ipopt.coarse_waypoints", "0"}});
    EXPECT_LE(std::abs(RelativeError(straight.metrics.energy,
                                     surface.metrics.energy)),
              1e-9);
    EXPECT_LE(std::abs(RelativeError(no_levels.metrics.energy,
                                     surface.metrics.energy)),
              1e-9);
    int faces_used = 0;
    for (const auto& [name, count] :
         surface.details.at("waypoints_per_face").items()) {
      faces_used += count.get<int>() > 0;
    }
    EXPECT_GE(faces_used, 2) << surface.details.dump();
  }
}

// At N = 60 the middle path runs suction -> trailing edge -> pressure, and how
// many waypoints sit on the narrow trailing-edge plane is a discrete choice
// with several local optima. The crossing search must find a strictly lower
// one than the smooth NLP alone, and the result must still be a KKT point.
TEST(IpoptTwoFaces, CrossingSearchLowersTheMiddlePathAtN60) {
  for (const std::string feasibility : {"outside", "on_surface"}) {
    SCOPED_TRACE(feasibility);
    Problem p = LoadPart("middle", feasibility);
    p.num_waypoints = 60;
    const std::map<std::string, std::string> no_cuts = {
        {"ipopt.cut_search", "false"}, {"ipopt.discrete_start", "false"}};
    const SolveResult with = SolveIpopt(p, no_cuts);
    std::map<std::string, std::string> neither = no_cuts;
    neither["ipopt.edge_search"] = "false";
    const SolveResult without = SolveIpopt(p, neither);
    EXPECT_EQ(with.status, SolveStatus::kConverged);
    EXPECT_GT(
        with.details.at("waypoints_per_face").at("trailing_edge").get<int>(),
        0);
    EXPECT_LT(with.metrics.energy, without.metrics.energy * (1 - 1e-6));
    EXPECT_LE(with.metrics.max_penetration, 1e-9);
    ExpectKkt(p, with.waypoints);
    // The shared cut search (corners are breaks too) gets there on its own,
    // and the defaults are no worse.
    const SolveResult cuts_only = SolveIpopt(
        p, {{"ipopt.edge_search", "false"}, {"ipopt.discrete_start", "false"}});
    EXPECT_LT(cuts_only.metrics.energy, without.metrics.energy * (1 - 1e-6));
    const SolveResult defaults = SolveIpopt(p);
    EXPECT_LE(defaults.metrics.energy, with.metrics.energy * (1 + 1e-9));
  }
}

// problems/extra/middle-detour.json in outside mode: the projected start
// splits across the part, and the detour round the far side needs more than
// 60 iterations to settle in the basin 27 % below the jump next to the goal
// that the other starts reach. Ceres's detours end there too.
TEST(IpoptTwoFaces, FarDetourSettlesInTheLowerBasin) {
  const Problem p = LoadPart("extra/middle-detour", "outside");
  const SolveResult r = SolveIpopt(p);
  const SolveResult one_start = SolveIpopt(
      p, {{"ipopt.multi_start", "false"}, {"ipopt.detour_start", "false"}});
  const std::unique_ptr<Solver> ceres = MakeSolver("ceres");
  const SolveResult reference = ceres->Solve(p, BuildRequest(p, *ceres, {}));
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  ASSERT_EQ(reference.status, SolveStatus::kConverged);
  EXPECT_EQ(r.details.at("starts").get<int>(), 5);
  EXPECT_LE(r.metrics.max_penetration, 1e-9);
  EXPECT_LT(r.metrics.energy, 0.8 * one_start.metrics.energy);
  EXPECT_NEAR(r.metrics.energy, reference.metrics.energy,
              1e-8 * reference.metrics.energy);
}

// A search trial whose iterate reaches a settled result (the incumbent, or
// an earlier trial's) on that result's face assignment takes it: the same
// path to the bit, fewer iterations.
TEST(IpoptSettledReuse, SamePathFewerIterations) {
  for (const auto& [part, mode] :
       std::vector<std::pair<std::string, std::string>>{
           {"middle", "outside"},
           {"middle", "on_surface"},
           {"extra/middle-flatback", "outside"}}) {
    SCOPED_TRACE(part + " " + mode);
    const Problem p = LoadPart(part, mode);
    const SolveResult reused = SolveIpopt(p);
    const SolveResult full = SolveIpopt(p, {{"ipopt.reuse_settled", "false"}});
    ASSERT_EQ(reused.status, SolveStatus::kConverged);
    ASSERT_EQ(full.status, SolveStatus::kConverged);
    EXPECT_EQ(full.details.at("settled_reuses"), 0);
    EXPECT_GT(reused.details.at("settled_reuses").get<int>(), 0);
    EXPECT_TRUE(reused.waypoints == full.waypoints);
    EXPECT_LT(reused.iterations, full.iterations);
  }
}

// problems/extra/middle-round-edge.json: Ipopt's solved path jumps through
// the part half-way, 7.2 % above the optimum round the trailing edge. From
// the search phase's detours its outer loop settles with waypoints bunched
// on the edge; evenly spaced, one of them reaches the optimum, where Ceres's
// continuation ends from every detour.
TEST(IpoptTwoFaces, SearchPhaseDetoursGoRoundTheTrailingEdge) {
  const Problem p = LoadPart("extra/middle-round-edge", "outside");
  const SolveResult r = SolveIpopt(p);
  const SolveResult without = SolveIpopt(p, {{"ipopt.detour_start", "false"}});
  const std::unique_ptr<Solver> ceres = MakeSolver("ceres");
  const SolveResult reference = ceres->Solve(p, BuildRequest(p, *ceres, {}));
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  ASSERT_EQ(reference.status, SolveStatus::kConverged);
  EXPECT_TRUE(r.details.at("detour_start").at("won").get<bool>());
  EXPECT_TRUE(without.details.at("detour_start").at("energies").empty());
  EXPECT_LE(r.metrics.max_penetration, 1e-9);
  EXPECT_GT(r.details.at("waypoints_per_face").at("trailing_edge").get<int>(),
            0);
  EXPECT_NEAR(r.metrics.energy, reference.metrics.energy,
              1e-8 * reference.metrics.energy);
  EXPECT_GT(without.metrics.energy, 1.05 * r.metrics.energy);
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
  const ipopt::PathNlp nlp(*p.solid, p.start, p.goal, n, rows);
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

// --------------------------------------------------------------- statuses

TEST(IpoptStatus, EveryReturnCodeIsMapped) {
  // Ipopt 3.11's ApplicationReturnStatus values (IpReturnCodes_inc.h).
  const std::map<int, SolveStatus> expected = {
      {0, SolveStatus::kConverged},        // Solve_Succeeded
      {1, SolveStatus::kAcceptable},       // Solved_To_Acceptable_Level
      {2, SolveStatus::kInfeasible},       // Infeasible_Problem_Detected
      {3, SolveStatus::kNumericalError},   // Search_Direction_Becomes_Too_Small
      {4, SolveStatus::kNumericalError},   // Diverging_Iterates
      {5, SolveStatus::kTimeLimit},        // User_Requested_Stop (our clock)
      {6, SolveStatus::kAcceptable},       // Feasible_Point_Found
      {-1, SolveStatus::kIterationLimit},  // Maximum_Iterations_Exceeded
      {-2, SolveStatus::kNumericalError},  // Restoration_Failed
      {-3, SolveStatus::kNumericalError},  // Error_In_Step_Computation
      {-4, SolveStatus::kTimeLimit},       // Maximum_CpuTime_Exceeded
      {-10, SolveStatus::kNumericalError},   // Not_Enough_Degrees_Of_Freedom
      {-11, SolveStatus::kNumericalError},   // Invalid_Problem_Definition
      {-12, SolveStatus::kNumericalError},   // Invalid_Option
      {-13, SolveStatus::kNumericalError},   // Invalid_Number_Detected
      {-100, SolveStatus::kNumericalError},  // Unrecoverable_Exception
      {-101, SolveStatus::kNumericalError},  // NonIpopt_Exception_Thrown
      {-102, SolveStatus::kNumericalError},  // Insufficient_Memory
      {-199, SolveStatus::kNumericalError},  // Internal_Error
  };
  const std::vector<int> codes = ipopt::AllReturnCodes();
  EXPECT_EQ(codes.size(), expected.size());
  std::set<std::string> names;
  for (int code : codes) {
    ASSERT_TRUE(expected.count(code)) << "unexpected code " << code;
    EXPECT_EQ(ipopt::StatusFromReturnCode(code), expected.at(code))
        << ipopt::ReturnCodeName(code);
    EXPECT_TRUE(names.insert(ipopt::ReturnCodeName(code)).second);
    EXPECT_EQ(ipopt::ReturnCodeName(code).find("unknown"), std::string::npos);
  }
  EXPECT_EQ(ipopt::StatusFromReturnCode(12345), SolveStatus::kNumericalError);
  EXPECT_EQ(ipopt::ReturnCodeName(12345), "unknown(12345)");
}

TEST(IpoptOptions, CommonToleranceAndIpoptTolReachIpopt) {
  const Problem p = LoadPart("root", "outside");
  EXPECT_EQ(SolveIpopt(p, {{"tolerance", "1e-7"}}).details.at("tol"), 1e-7);
  // The solver's own key wins over the common one.
  EXPECT_EQ(SolveIpopt(p, {{"tolerance", "1e-7"}, {"ipopt.tol", "1e-9"}})
                .details.at("tol"),
            1e-9);
  // A loose tolerance is visibly looser: fewer iterations than the default.
  EXPECT_LT(SolveIpopt(p, {{"tolerance", "1e-1"}}).iterations,
            SolveIpopt(p).iterations);
}

TEST(IpoptStatus, LimitsComeBackAsLimitStatuses) {
  const Problem p = Cylinder(0.95, 0.9 * kPi, 2.0, 400, "outside");
  SolveResult r = SolveIpopt(p, {{"max_iterations", "1"}});
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit);
  EXPECT_EQ(r.details.at("ipopt_status"), "Maximum_Iterations_Exceeded");
  EXPECT_EQ(r.waypoints.rows(), 400);  // still a full path
  r = SolveIpopt(p, {{"max_time_s", "1e-9"}});
  EXPECT_EQ(r.status, SolveStatus::kTimeLimit);
  r = SolveIpopt(p, {{"ipopt.max_iter", "0"}});
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit);
}

// ---------------------------------------------------------------- options

TEST(IpoptOptions, AnyIpoptOptionPassesThroughTyped) {
  const std::unique_ptr<Solver> solver = MakeSolver("ipopt");
  const nlohmann::json o = solver->ResolveOptions({{"mu_strategy", "adaptive"},
                                                   {"max_iter", "77"},
                                                   {"acceptable_tol", "1e-5"},
                                                   {"init", "straight"}});
  EXPECT_EQ(o.at("mu_strategy"), "adaptive");
  EXPECT_TRUE(o.at("max_iter").is_number_integer());
  EXPECT_EQ(o.at("max_iter").get<int>(), 77);
  EXPECT_TRUE(o.at("acceptable_tol").is_number_float());
  EXPECT_EQ(o.at("init"), "straight");
  // Defaults: quiet, no banner, MUMPS.
  EXPECT_EQ(o.at("print_level").get<int>(), 0);
  EXPECT_EQ(o.at("sb"), "yes");
  EXPECT_EQ(o.at("linear_solver"), "mumps");
  // And they reach Ipopt: an adaptive-mu run still finds the optimum.
  const Problem p = Cylinder(0.95, 0.7 * kPi, 2.0, 30, "outside");
  const SolveResult r = SolveIpopt(p, {{"ipopt.mu_strategy", "adaptive"}});
  EXPECT_LE(
      std::abs(RelativeError(r.metrics.energy,
                             CylinderOptimalEnergy(0.95, 0.7 * kPi, 2.0, 30))),
      1e-8);
  EXPECT_EQ(r.options.at("ipopt.mu_strategy"), "adaptive");
}

void ExpectInputError(const std::map<std::string, std::string>& raw,
                      const std::string& field) {
  const std::unique_ptr<Solver> solver = MakeSolver("ipopt");
  try {
    solver->ResolveOptions(raw);
    ADD_FAILURE() << "no error for " << field;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(IpoptOptions, BadOptionsNameTheKey) {
  ExpectInputError({{"no_such_option", "1"}}, "ipopt.no_such_option");
  ExpectInputError({{"max_iter", "many"}}, "ipopt.max_iter");
  ExpectInputError({{"max_iter", "1.5"}}, "ipopt.max_iter");
  ExpectInputError({{"tol", "-1"}}, "ipopt.tol");  // Ipopt: tol > 0
  ExpectInputError({{"tol", "abc"}}, "ipopt.tol");
  ExpectInputError({{"mu_strategy", "fastest"}}, "ipopt.mu_strategy");
  ExpectInputError({{"init", "random"}}, "ipopt.init");
  ExpectInputError({{"max_rounds", "0"}}, "ipopt.max_rounds");
  ExpectInputError({{"coarse_waypoints", "2"}}, "ipopt.coarse_waypoints");
  ExpectInputError({{"refine_ratio", "1"}}, "ipopt.refine_ratio");
}

// bladepath's own keys must not shadow an Ipopt option.
TEST(IpoptOptions, OwnKeysAreNotIpoptOptions) {
  EXPECT_TRUE(ipopt::IsIpoptOption("tol"));
  EXPECT_TRUE(ipopt::IsIpoptOption("mumps_pivot_order"));
  EXPECT_FALSE(ipopt::IsIpoptOption("no_such_option"));
  const std::unique_ptr<Solver> solver = MakeSolver("ipopt");
  for (const OptionSpec& spec : solver->option_specs()) {
    EXPECT_FALSE(ipopt::IsIpoptOption(spec.key)) << spec.key;
  }
}

std::string RunCli(const std::string& args, int* exit_code) {
  const std::string cmd =
      std::string(BLADEPATH_CLI) + " " + args + " 2>/dev/null";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buffer[4096];
  size_t got;
  while ((got = fread(buffer, 1, sizeof buffer, pipe)) > 0)
    out.append(buffer, got);
  const int status = pclose(pipe);
  *exit_code = WEXITSTATUS(status);
  return out;
}

TEST(IpoptCli, StdoutIsOnlyTheResultEvenWhenVerbose) {
  const std::string problem =
      std::string(BLADEPATH_SOURCE_DIR) + "/problems/root.json";
  for (const std::string extra : {"", " --set ipopt.print_level=5"}) {
    int code = -1;
    const std::string out =
        RunCli("solve " + problem + " --solver ipopt" + extra, &code);
    EXPECT_EQ(code, 0) << extra;
    const nlohmann::json j = nlohmann::json::parse(out);  // throws on banner
    EXPECT_EQ(j.at("solver"), "ipopt");
    EXPECT_EQ(j.at("status"), "converged");
  }
  int code = -1;
  RunCli("solve " + problem + " --solver ipopt --set ipopt.bogus=1", &code);
  EXPECT_EQ(code, 2);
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

TEST(IpoptWarmStart, CliInitFromStraightSolverResult) {
  const std::string problem =
      std::string(BLADEPATH_SOURCE_DIR) + "/problems/middle.json";
  const std::string init_file = testing::TempDir() + "/ipopt_init.json";
  int code = -1;
  RunCli("solve " + problem + " --solver straight --out " + init_file, &code);
  ASSERT_EQ(code, 3);  // the straight line is not a solution
  const std::string out =
      RunCli("solve " + problem + " --solver ipopt --init " + init_file, &code);
  EXPECT_EQ(code, 0);
  const nlohmann::json j = nlohmann::json::parse(out);
  EXPECT_EQ(j.at("details").at("init"), "warm_start");
  const SolveResult cold = SolveIpopt(LoadPart("middle", "outside"));
  EXPECT_LE(std::abs(RelativeError(j.at("energy").get<double>(),
                                   cold.metrics.energy)),
            1e-9);
}

// ----------------------------------------------------- pieces and contract

TEST(IpoptInit, SurfacePathTakesTheShorterWayAround) {
  const Problem p = Cylinder(0.95, 0.95 * kPi, 2.0, 101, "outside");
  const Path path = ipopt::SurfaceInitialPath(p, p.num_waypoints);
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

TEST(IpoptContract, DeterministicAndDetailed) {
  const Problem p = LoadPart("middle", "outside");
  const SolveResult a = SolveIpopt(p);
  const SolveResult b = SolveIpopt(p);
  EXPECT_TRUE((a.waypoints.array() == b.waypoints.array()).all());
  for (const char* key : {"iterations", "kkt_error", "time_ms",
                          "assignment_rounds", "ipopt_status", "levels"}) {
    EXPECT_TRUE(a.details.contains(key)) << key;
  }
  EXPECT_EQ(a.details.at("iterations").get<int>(), a.iterations);
  EXPECT_LE(a.details.at("kkt_error").get<double>(), 1e-6);
  EXPECT_GE(a.details.at("assignment_rounds").get<int>(), 1);
}

// ipopt_options.cc replaces libipopt's getrusage-based task clocks. libipopt
// calls them through its PLT, which binds to the first definition in the
// global lookup scope: that must be ours, not libipopt's.
TEST(IpoptSpeed, TimingHooksInterposeIpopts) {
  for (const char* name : {"_ZN5Ipopt7CpuTimeEv", "_ZN5Ipopt7SysTimeEv"}) {
    void* bound = dlsym(RTLD_DEFAULT, name);
    ASSERT_NE(bound, nullptr) << name;
    Dl_info info;
    ASSERT_NE(dladdr(bound, &info), 0) << name;
    EXPECT_EQ(std::string(info.dli_fname).find("libipopt"), std::string::npos)
        << name << " resolves into " << info.dli_fname;
  }
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "_ZN5Ipopt7CpuTimeEv"),
            reinterpret_cast<void*>(&Ipopt::CpuTime));
  EXPECT_EQ(Ipopt::SysTime(), 0.0);
  const double t0 = Ipopt::CpuTime();
  EXPECT_GE(Ipopt::CpuTime(), t0);  // monotonic
}

// ... and MUMPS's per-call sizing of a save to disk (ipopt_options.cc).
TEST(IpoptSpeed, MumpsSaveSizingIsInterposed) {
  const char* name = "__dmumps_save_restore_MOD_dmumps_compute_memory_save";
  void* bound = dlsym(RTLD_DEFAULT, name);
  ASSERT_NE(bound, nullptr);
  Dl_info info;
  ASSERT_NE(dladdr(bound, &info), 0);
  EXPECT_EQ(std::string(info.dli_fname).find("dmumps"), std::string::npos)
      << name << " resolves into " << info.dli_fname;
  // The solves themselves are unchanged: see every other test here.
  const SolveResult r = SolveIpopt(LoadPart("middle", "outside"));
  EXPECT_EQ(r.status, SolveStatus::kConverged);
}

}  // namespace
}  // namespace bladepath
