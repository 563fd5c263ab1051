// The Ipopt backend's optima checked by stationarity: the KKT conditions of
// the path problem against the shared layer's faces, on cylinders, the
// default parts and two-face solids whose path wraps over an edge.
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/ipopt/face_assignment.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using testing::LoadPart;
using testing::RelativeError;

constexpr double kPi = 3.14159265358979323846;

SolveResult SolveIpopt(const Problem& problem,
                       const std::map<std::string, std::string>& set = {},
                       const std::optional<Path>& init = std::nullopt) {
  return testing::SolveWith("ipopt", problem, set, init);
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
  const Problem p = ParseProblem(
      testing::CylinderProblemJson(0.95, 0.9 * kPi, 1.5, 40, "on_surface"));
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
    const Problem p = ParseProblem(
        testing::CylinderProblemJson(0.95, 0.9 * kPi, 1.5, 40, feasibility));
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
                       {"search.cut_search", "false"},
                       {"search.discrete_start", "false"},
                       {"search.proof", "false"}});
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
// with several local optima. The shared cut search's corner moves must find a
// strictly lower one than the smooth NLP alone, and the result must still be
// a KKT point.
TEST(IpoptTwoFaces, CornerMovesLowerTheMiddlePathAtN60) {
  for (const std::string feasibility : {"outside", "on_surface"}) {
    SCOPED_TRACE(feasibility);
    Problem p = LoadPart("middle", feasibility);
    p.num_waypoints = 60;
    const SolveResult with =
        SolveIpopt(p, {{"search.strategy", "search"},
                       {"search.proof", "false"},
                       {"search.discrete_start", "false"}});
    const SolveResult without =
        SolveIpopt(p, {{"search.strategy", "search"},
                       {"search.proof", "false"},
                       {"search.cut_search", "false"},
                       {"search.discrete_start", "false"}});
    EXPECT_EQ(with.status, SolveStatus::kConverged);
    EXPECT_GT(
        with.details.at("waypoints_per_face").at("trailing_edge").get<int>(),
        0);
    EXPECT_LT(with.metrics.energy, without.metrics.energy * (1 - 1e-6));
    EXPECT_LE(with.metrics.max_penetration, 1e-9);
    ExpectKkt(p, with.waypoints);
    const SolveResult defaults = SolveIpopt(p);
    EXPECT_LE(defaults.metrics.energy, with.metrics.energy * (1 + 1e-9));
  }
}

// A search trial whose iterate reaches a settled result (the incumbent, or
// an earlier trial's) on that result's face assignment takes it: the same
// path to the bit, fewer iterations.
TEST(IpoptSettledReuse, SamePathFewerIterations) {
  for (const auto& [part, mode] :
       std::vector<std::pair<std::string, std::string>>{
           {"extra/middle-flatback", "on_surface"},
           {"extra/middle-detour", "on_surface"}}) {
    SCOPED_TRACE(part + " " + mode);
    const Problem p = LoadPart(part, mode);
    const SolveResult reused = SolveIpopt(
        p, {{"search.strategy", "search"}, {"search.proof", "false"}});
    const SolveResult full = SolveIpopt(p, {{"search.strategy", "search"},
                                            {"search.proof", "false"},
                                            {"search.reuse_settled", "false"}});
    ASSERT_EQ(reused.status, SolveStatus::kConverged);
    ASSERT_EQ(full.status, SolveStatus::kConverged);
    EXPECT_EQ(full.details.at("settled_reuses"), 0);
    EXPECT_GT(reused.details.at("settled_reuses").get<int>(), 0);
    EXPECT_TRUE(reused.waypoints == full.waypoints);
    EXPECT_LT(reused.iterations, full.iterations);
  }
}

}  // namespace
}  // namespace bladepath
