// The Ceres backend's solves: closed-form optima, stationarity, multi-face
// solids, both feasibility modes and the energy mode (its interface:
// ceres_interface_test.cc; the searches over its refinement:
// ceres_search_test.cc). Every result is judged by the shared metrics.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>

#include "nn_sa/penalty_network.h"
#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/ceres/ceres_internal.h"
#include "solvers/ceres/cost_functions.h"
#include "solvers/constraints/face.h"
#include "solvers/constraints/reach.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using Settings = std::map<std::string, std::string>;

SolveResult SolveWithCeres(const Problem& problem, const Settings& set = {},
                           const std::optional<Path>& init = std::nullopt,
                           const std::string& name = "ceres") {
  return testing::SolveWith(name, problem, set, init);
}

// Gradient of E_l = sum |P_{i+1} - P_i|^2 at waypoint i.
Vec3 EnergyGradient(const Path& path, int i) {
  const Vec3 p = path.row(i).transpose();
  const Vec3 prev = path.row(i - 1).transpose();
  const Vec3 next = path.row(i + 1).transpose();
  return 2.0 * (2.0 * p - prev - next);
}

// ---- Analytic Jacobians
// ------------------------------------------------------

// Central differences of every residual of the face set's rows read by
// ConstraintRowCost (outside: kAtMost or kEqual on the assigned face;
// on_surface: kEqual on it, kAtLeast on the others) and of the energy cost,
// at points spread over each default part's box (either side of every face,
// every face assigned, both activity states).
TEST(CeresJacobians, MatchCentralDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const std::string part : {"root", "middle", "tip"}) {
    const Problem problem =
        LoadProblem(testing::SourcePath("problems/" + part + ".json"));
    const Solid& solid = *problem.solid;
    const BoundingBox& box = solid.bounding_box();
    const nn_sa::PenaltyNetwork network(solid);
    nn_sa::Temperatures t;
    t.output = 0.3;
    t.faces = Eigen::VectorXd::Constant(solid.num_faces(), 0.2);
    ceres_backend::PenaltyState state;
    state.sqrt_weight = 7.0;
    state.faces.assign(3, {0, false});  // waypoint 1 between fixed ends
    constraints::FaceSet outside(solid, Feasibility::kOutside, state.faces);
    constraints::FaceSet on_surface(solid, Feasibility::kOnSurface,
                                    state.faces);
    std::vector<std::unique_ptr<ceres::CostFunction>> costs;
    costs.push_back(std::make_unique<ceres_backend::ConstraintRowCost>(
        &outside, 0, outside.num_rows(), &state, false));
    costs.push_back(std::make_unique<ceres_backend::ConstraintRowCost>(
        &on_surface, 0, on_surface.num_rows(), &state, false));
    costs.push_back(
        std::make_unique<ceres_backend::NetworkPenaltyCost>(&network, &t));
    for (int trial = 0; trial < 60; ++trial) {
      const Vec3 p =
          box.min - 0.2 * (box.max - box.min) +
          1.4 * Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.max - box.min);
      state.faces[1].face = trial % solid.num_faces();
      state.faces[1].held = trial % 2 == 1;
      outside.Assign(state.faces);
      on_surface.Assign(state.faces);
      for (const auto& cost : costs) {
        const int m = cost->num_residuals();
        std::vector<double> r(m), jac(3 * m), rp(m), rm(m);
        const double* params[] = {p.data()};
        double* jacs[] = {jac.data()};
        ASSERT_TRUE(cost->Evaluate(params, r.data(), jacs));
        for (int k = 0; k < 3; ++k) {
          const double h = 1e-6;
          Vec3 pp = p, pm = p;
          pp[k] += h;
          pm[k] -= h;
          const double* params_p[] = {pp.data()};
          const double* params_m[] = {pm.data()};
          ASSERT_TRUE(cost->Evaluate(params_p, rp.data(), nullptr));
          ASSERT_TRUE(cost->Evaluate(params_m, rm.data(), nullptr));
          for (int i = 0; i < m; ++i) {
            // Skip the hinge kinks, where one side of the difference is 0.
            if ((rp[i] == 0.0) != (rm[i] == 0.0)) continue;
            const double fd = (rp[i] - rm[i]) / (2 * h);
            EXPECT_NEAR(jac[3 * i + k], fd, 1e-5 * (1.0 + std::abs(fd)))
                << part << " trial " << trial << " residual " << i;
          }
        }
      }
    }
  }
}

// A two-waypoint row (ReachSet: step_max 0.2, step_min 0.05) through
// ConstraintRowCost: its Jacobian in both parameter blocks against central
// differences, the quotient's derivative included, on steps above, below
// and within the bounds; zero while the robot's rows are off.
TEST(CeresJacobians, RobotRowMatchesCentralDifferences) {
  const constraints::ReachSet set(3, 0.2, 0.05);
  ceres_backend::PenaltyState state;
  state.sqrt_weight = 3.0;
  const ceres_backend::ConstraintRowCost cost(&set, 1, 1, &state, true);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int outside = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 p0(u(rng), u(rng), u(rng));
    const double length = 0.02 + 0.3 * (trial % 10) / 9.0;
    const Vec3 p1 = p0 + length * Vec3(u(rng), u(rng), u(rng)).normalized();
    double r = 0.0;
    double jac[2][3];
    const double* params[] = {p0.data(), p1.data()};
    double* jacs[] = {jac[0], jac[1]};
    ASSERT_TRUE(cost.Evaluate(params, &r, jacs));
    if (r == 0.0) continue;
    ++outside;
    for (int b = 0; b < 2; ++b) {
      for (int k = 0; k < 3; ++k) {
        const double h = 1e-7;
        Vec3 plus[2] = {p0, p1}, minus[2] = {p0, p1};
        plus[b][k] += h;
        minus[b][k] -= h;
        double rp = 0.0, rm = 0.0;
        const double* pp[] = {plus[0].data(), plus[1].data()};
        const double* pm[] = {minus[0].data(), minus[1].data()};
        ASSERT_TRUE(cost.Evaluate(pp, &rp, nullptr));
        ASSERT_TRUE(cost.Evaluate(pm, &rm, nullptr));
        const double fd = (rp - rm) / (2 * h);
        EXPECT_NEAR(jac[b][k], fd, 1e-6 * (1.0 + std::abs(fd)))
            << "trial " << trial << " block " << b << " d/dx" << k;
      }
    }
    state.robot_rows = false;
    ASSERT_TRUE(cost.Evaluate(params, &r, jacs));
    EXPECT_EQ(r, 0.0);
    EXPECT_EQ(Vec3(jac[1][0], jac[1][1], jac[1][2]), Vec3::Zero());
    state.robot_rows = true;
  }
  EXPECT_GE(outside, 20);
}

// ---- Closed-form cylinders -------------------------------------------------

struct CylinderCase {
  double dtheta;
  double dz;
  int waypoints;
  const char* feasibility;
};

class CeresCylinder : public ::testing::TestWithParam<CylinderCase> {};

// E* = n (4 R^2 sin^2(|dtheta| / 2n) + (dz / n)^2) to 1e-8 relative, with no
// waypoint inside (outside) or off the surface (on_surface) by > 1e-9 m.
TEST_P(CeresCylinder, ReachesClosedFormOptimum) {
  const CylinderCase c = GetParam();
  const double radius = 0.95;
  const Problem problem = ParseProblem(testing::CylinderProblemJson(
      radius, c.dtheta, c.dz, c.waypoints, c.feasibility));
  const SolveResult r = SolveWithCeres(problem);
  const double expected =
      CylinderOptimalEnergy(radius, c.dtheta, c.dz, c.waypoints);
  EXPECT_EQ(r.status, SolveStatus::kConverged) << r.details.dump();
  EXPECT_NEAR(r.metrics.energy, expected, 1e-8 * expected);
  EXPECT_LE(r.metrics.max_penetration, 1e-9);
  if (problem.feasibility == Feasibility::kOnSurface) {
    EXPECT_LE(r.metrics.max_surface_gap, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(
    ClosedForm, CeresCylinder,
    ::testing::Values(CylinderCase{0.5 * M_PI, 2.0, 30, "outside"},
                      CylinderCase{-0.7 * M_PI, 1.0, 50, "outside"},
                      CylinderCase{0.95 * M_PI, 2.0, 40, "outside"},
                      CylinderCase{-0.95 * M_PI, 0.5, 200, "outside"},
                      CylinderCase{0.95 * M_PI, 2.0, 2000, "outside"},
                      CylinderCase{0.9 * M_PI, 2.0, 10000, "outside"},
                      CylinderCase{0.6 * M_PI, 1.5, 60, "on_surface"},
                      CylinderCase{0.95 * M_PI, 2.0, 500, "on_surface"}));

// A near tie between going round the side and over the bottom cap's edge
// (R = 1.8, |dtheta| = 0.76 pi, the cap 0.5 below the start): a coarse level
// that cuts the cap's corner ranks the cap path first; the default must not.
TEST(CeresCylinderCapTie, FindsTheLateralOptimum) {
  const double radius = 1.80428, dtheta = -2.38727, dz = 0.258002;
  const Problem problem =
      ParseProblem(testing::CylinderProblemJson(radius, dtheta, dz, 90));
  const SolveResult r = SolveWithCeres(problem);
  const double expected = CylinderOptimalEnergy(radius, dtheta, dz, 90);
  EXPECT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_NEAR(r.metrics.energy, expected, 1e-8 * expected);
}

// The root part is a cylinder: its default problem has a closed form too.
TEST(CeresDefaultParts, RootMatchesClosedForm) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/root.json"));
  const double radius = problem.solid->parameters().at("radius").get<double>();
  const double dtheta = std::atan2(problem.goal.y(), problem.goal.x()) -
                        std::atan2(problem.start.y(), problem.start.x());
  const double dz = problem.goal.z() - problem.start.z();
  const SolveResult r = SolveWithCeres(problem);
  const double expected =
      CylinderOptimalEnergy(radius, dtheta, dz, problem.num_waypoints);
  EXPECT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_NEAR(r.metrics.energy, expected, 1e-8 * expected);
  EXPECT_LE(r.metrics.max_penetration, 1e-9);
}

// ---- Stationarity ----------------------------------------------------------

// KKT at the result: waypoints on a face have grad E_l parallel to grad F of
// that face with multiplier of the right sign (grad E . grad F <= 0 for the
// constraint F <= 0); waypoints off every face have grad E_l = 0.
void ExpectStationary(const Problem& problem, const Path& path,
                      double rel_tol) {
  const Solid& solid = *problem.solid;
  double scale = 0.0;
  for (int i = 1; i + 1 < path.rows(); ++i) {
    scale = std::max(scale, EnergyGradient(path, i).norm());
  }
  ASSERT_GT(scale, 0.0);
  int on_face = 0;
  for (int i = 1; i + 1 < path.rows(); ++i) {
    const Vec3 p = path.row(i).transpose();
    const Vec3 g = EnergyGradient(path, i);
    if (solid.BoundaryDistance(p) > 1e-7) {
      EXPECT_LE(g.norm(), rel_tol * scale) << "free waypoint " << i;
      continue;
    }
    // On the boundary: a face through p (|F| / |grad F| tiny).
    int face = -1;
    int faces_through = 0;
    for (int m = 0; m < solid.num_faces(); ++m) {
      if (std::abs(SignedDistanceEstimate(solid.face(m), p)) < 1e-7) {
        face = m;
        ++faces_through;
      }
    }
    ASSERT_GE(face, 0) << "waypoint " << i;
    if (faces_through > 1) continue;  // on an edge: a cone of multipliers
    ++on_face;
    const Vec3 n = solid.face(face).Gradient(p).normalized();
    const Vec3 tangential = g - g.dot(n) * n;
    EXPECT_LE(tangential.norm(), rel_tol * scale) << "waypoint " << i;
    if (problem.feasibility == Feasibility::kOutside) {
      EXPECT_LE(g.dot(n), rel_tol * scale) << "multiplier sign, waypoint " << i;
    }
  }
  EXPECT_GT(on_face, 0);
}

TEST(CeresStationarity, CylinderNearAntipodal) {
  const Problem problem =
      ParseProblem(testing::CylinderProblemJson(0.95, 0.95 * M_PI, 2.0, 60));
  const SolveResult r = SolveWithCeres(problem);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  ExpectStationary(problem, r.waypoints, 1e-6);
}

TEST(CeresStationarity, DefaultPartsAndCrossingInMiddle) {
  for (const std::string part : {"root", "middle", "tip"}) {
    const Problem problem =
        LoadProblem(testing::SourcePath("problems/" + part + ".json"));
    const SolveResult r = SolveWithCeres(problem);
    EXPECT_EQ(r.status, SolveStatus::kConverged) << part;
    EXPECT_LE(r.metrics.max_penetration, 1e-9) << part;
    ExpectStationary(problem, r.waypoints, 1e-6);
    if (part == "middle") {
      // The path crosses from one face to another.
      std::set<int> faces;
      for (int i = 1; i + 1 < r.waypoints.rows(); ++i) {
        const Vec3 p = r.waypoints.row(i).transpose();
        if (problem.solid->BoundaryDistance(p) < 1e-9) {
          faces.insert(problem.solid->NearestFace(p));
        }
      }
      EXPECT_GE(faces.size(), 2u);
    }
  }
}

// ---- A thin edge: the manifold polish --------------------------------------

// A thin elliptic cone (edge radius b^2/a ~ 1.7 cm) with the path round the
// edge: Gauss-Newton on the penalty crawls (an iteration limit without the
// polish); with it the result is converged and satisfies KKT.
nlohmann::json ThinConeJson() {
  return {{"name", "thin-cone"},
          {"solid",
           {{"type", "elliptic_cone"},
            {"semi_axis_a", 0.8705536718941123},
            {"semi_axis_b", 0.12103582954795593},
            {"apex_z", 6.0},
            {"z_min", 0.0},
            {"z_max", 3.5}}},
          {"start",
           {-0.41268005802392255, 0.06430524192419663, 1.7278186184337616}},
          {"goal",
           {-0.37900419816103387, -0.10202710023667413, 0.3075768607854044}},
          {"waypoints", 60},
          {"feasibility", "outside"}};
}

TEST(CeresThinEdge, PolishSettlesSlowConvergence) {
  const Problem problem = ParseProblem(ThinConeJson());
  const SolveResult r = SolveWithCeres(problem);
  EXPECT_EQ(r.status, SolveStatus::kConverged) << r.details.dump();
  EXPECT_TRUE(r.details.at("polish").at("accepted").get<bool>());
  EXPECT_LE(r.metrics.max_penetration, 1e-9);
  ExpectStationary(problem, r.waypoints, 1e-6);
  const SolveResult unpolished =
      SolveWithCeres(problem, {{"ceres.polish", "false"}});
  EXPECT_GE(unpolished.metrics.energy, r.metrics.energy);
}

// ---- A two-face solid with an independent optimum ---------------------------

// Box -3 < x < 1, -3 < y < 1, -3 < z < 3; the path goes from face x = 1 to
// face y = 1 around their convex edge. With waypoints 1..k on x = 1 and
// k+1..n-1 on y = 1 the optimum is an unconstrained least-squares problem in
// the free coordinates (z decouples: evenly spaced, c^2 / n); the best valid
// split (every waypoint on the part of its plane that bounds the box) is the
// on-surface optimum, and the outside optimum too (every waypoint presses on
// a plane).
nlohmann::json BoxProblemJson(double a, double c, int waypoints,
                              const std::string& feasibility) {
  auto plane = [](const std::string& name, Vec3 b, double offset) {
    return nlohmann::json{{"name", name},
                          {"A", {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
                          {"b", {b.x(), b.y(), b.z()}},
                          {"c", offset}};
  };
  return {
      {"name", "box-edge"},
      {"solid",
       {{"type", "quadrics"},
        {"faces",
         {plane("px", Vec3(-1, 0, 0), 1.0), plane("py", Vec3(0, -1, 0), 1.0),
          plane("mx", Vec3(1, 0, 0), 3.0), plane("my", Vec3(0, 1, 0), 3.0),
          plane("mz", Vec3(0, 0, 1), 3.0), plane("pz", Vec3(0, 0, -1), 3.0)}}}},
      {"start", {1.0, 1.0 - a, 0.0}},
      {"goal", {1.0 - a, 1.0, c}},
      {"waypoints", waypoints},
      {"feasibility", feasibility}};
}

double BoxEdgeOptimum(double a, double c, int waypoints) {
  const int n = waypoints - 1;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= n - 1; ++k) {
    // Q_i = q0_i + e_i u_i for free i; rows: 2 per segment.
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(2 * n, n - 1);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(2 * n);
    auto point = [&](int i, Eigen::Vector2d* q0, Eigen::Vector2d* e) {
      if (i == 0) {
        *q0 = {1.0, 1.0 - a};
        e->setZero();
      } else if (i == n) {
        *q0 = {1.0 - a, 1.0};
        e->setZero();
      } else if (i <= k) {
        *q0 = {1.0, 0.0};
        *e = {0.0, 1.0};
      } else {
        *q0 = {0.0, 1.0};
        *e = {1.0, 0.0};
      }
    };
    for (int s = 0; s < n; ++s) {
      Eigen::Vector2d q0a, ea, q0b, eb;
      point(s, &q0a, &ea);
      point(s + 1, &q0b, &eb);
      // Row: (q0b + eb u_{s+1}) - (q0a + ea u_s)
      if (s + 1 <= n - 1) m.block<2, 1>(2 * s, s) += eb;
      if (s >= 1) m.block<2, 1>(2 * s, s - 1) -= ea;
      rhs.segment<2>(2 * s) = -(q0b - q0a);
    }
    const Eigen::VectorXd u = m.colPivHouseholderQr().solve(rhs);
    bool valid = true;
    for (int i = 1; i <= n - 1; ++i) valid = valid && u[i - 1] <= 1.0 + 1e-12;
    if (!valid) continue;
    best = std::min(best, (m * u - rhs).squaredNorm() + c * c / n);
  }
  return best;
}

TEST(CeresTwoFaces, BoxEdgeMatchesIndependentOptimumInBothModes) {
  const double a = 1.0, c = 1.0;
  for (const int waypoints : {7, 12, 25}) {
    const double expected = BoxEdgeOptimum(a, c, waypoints);
    ASSERT_TRUE(std::isfinite(expected));
    for (const std::string feasibility : {"outside", "on_surface"}) {
      const Problem problem =
          ParseProblem(BoxProblemJson(a, c, waypoints, feasibility));
      const SolveResult r = SolveWithCeres(problem);
      EXPECT_TRUE(IsSuccess(r.status)) << feasibility << " " << waypoints;
      EXPECT_NEAR(r.metrics.energy, expected, 1e-8 * expected)
          << feasibility << " N=" << waypoints;
      EXPECT_LE(r.metrics.max_penetration, 1e-9);
      if (feasibility == "on_surface") {
        EXPECT_LE(r.metrics.max_surface_gap, 1e-9);
      }
    }
  }
}

// ---- Energy mode ------------------------------------------------------------

// The seed's E = E_l + E_c at fixed temperatures: the result is a stationary
// point of E (grad E_l + grad C_i = 0 per waypoint), it is no worse than the
// straight line it starts from, and the reported E is recomputable.
class CeresEnergyMode : public ::testing::TestWithParam<const char*> {};

TEST_P(CeresEnergyMode, StationaryPointOfSeedEnergy) {
  const Problem problem = LoadProblem(testing::SourcePath("problems/tip.json"));
  const double t0 = 0.1, tm = 0.1;
  const SolveResult r =
      SolveWithCeres(problem,
                     {{"ceres_energy.energy_minimizer", GetParam()},
                      {"ceres_energy.temperature", std::to_string(t0)},
                      {"ceres_energy.face_temperature", std::to_string(tm)}},
                     std::nullopt, "ceres_energy");
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.details.dump();
  const nn_sa::PenaltyNetwork network(*problem.solid);
  nn_sa::Temperatures t;
  t.output = t0;
  t.faces = Eigen::VectorXd::Constant(problem.solid->num_faces(), tm);
  auto seed_energy = [&](const Path& path) {
    double e = PathEnergy(path);
    for (int i = 1; i + 1 < path.rows(); ++i) {
      e += network.Penalty(path.row(i).transpose(), t);
    }
    return e;
  };
  const double e = seed_energy(r.waypoints);
  EXPECT_NEAR(r.details.at("seed_energy").get<double>(), e, 1e-12 * e);
  EXPECT_LT(e, seed_energy(StraightLinePath(problem)));
  double scale = 0.0, worst = 0.0;
  for (int i = 1; i + 1 < r.waypoints.rows(); ++i) {
    const Vec3 gl = EnergyGradient(r.waypoints, i);
    const Vec3 gc = network.PenaltyGradient(r.waypoints.row(i).transpose(), t);
    scale = std::max(scale, gl.norm() + gc.norm());
    worst = std::max(worst, (gl + gc).norm());
  }
  EXPECT_LE(worst, 1e-6 * scale);
}

INSTANTIATE_TEST_SUITE_P(Minimizers, CeresEnergyMode,
                         ::testing::Values("lbfgs", "levenberg_marquardt",
                                           "dogleg"));

// Every minimiser finds the same fixed point from the same straight start.
TEST(CeresEnergyModeAgreement, MinimizersReachTheSameEnergy) {
  const Problem problem = LoadProblem(testing::SourcePath("problems/tip.json"));
  std::vector<double> energies;
  for (const char* m : {"lbfgs", "levenberg_marquardt", "dogleg"}) {
    const SolveResult r =
        SolveWithCeres(problem,
                       {{"ceres_energy.energy_minimizer", m},
                        {"ceres_energy.temperature", "1"},
                        {"ceres_energy.face_temperature", "1"}},
                       std::nullopt, "ceres_energy");
    EXPECT_EQ(r.status, SolveStatus::kConverged) << m;
    energies.push_back(r.details.at("seed_energy").get<double>());
  }
  EXPECT_NEAR(energies[1], energies[0], 1e-9 * energies[0]);
  EXPECT_NEAR(energies[2], energies[0], 1e-9 * energies[0]);
}

}  // namespace
}  // namespace bladepath
