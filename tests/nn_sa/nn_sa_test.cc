// The seed's NN/SA method (nn_sa/): network, schedules, alpha, flow,
// RK4 and the acceptance runs of issues 3 and 17.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <string>

#include "nn_sa/alpha.h"
#include "nn_sa/dynamics.h"
#include "nn_sa/integrator.h"
#include "nn_sa/nn_sa_solver.h"
#include "nn_sa/penalty_network.h"
#include "nn_sa/reference.h"
#include "nn_sa/schedule.h"
#include "problems/metrics.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using nn_sa::PenaltyNetwork;
using nn_sa::Temperatures;

Problem Cylinder(double radius, double dtheta, double dz = 2.0, int n = 22) {
  return ParseProblem(testing::CylinderProblemJson(radius, dtheta, dz, n));
}

Temperatures Uniform(int faces, double t0, double tm) {
  Temperatures t;
  t.output = t0;
  t.faces = Eigen::VectorXd::Constant(faces, tm);
  return t;
}

SolveResult SolveNnSa(const Problem& problem,
                      const std::map<std::string, std::string>& set = {}) {
  const std::unique_ptr<Solver> solver = MakeSolver("nn_sa");
  return solver->Solve(problem, BuildRequest(problem, *solver, set));
}

TEST(NnSaNetwork, OutputTendsToOneInsideAndZeroOutsideAsTemperaturesFall) {
  const Problem p = Cylinder(0.95, 0.8 * M_PI);
  const PenaltyNetwork net(*p.solid);
  EXPECT_DOUBLE_EQ(net.theta_i(), -2.5);  // -(M - 1/2), M = 3
  const Vec3 deep(0.1, -0.2, 1.5);        // F_side = 0.85, planes >= 1
  const Vec3 outside(1.5, 0.3, 1.5);      // F_side = -1.4
  nn_sa::ScheduleParams cauchy;
  cauchy.kind = nn_sa::ScheduleKind::kCauchy;
  double last_in = 0.0, last_out = 1.0;
  for (double t : {1.0, 10.0, 100.0, 1000.0}) {
    Temperatures temps = Uniform(3, 0, 0);
    nn_sa::FillTemperatures(cauchy, t, 1.0, Eigen::VectorXd::Ones(3), &temps);
    const double c_in = net.Penalty(deep, temps);
    const double c_out = net.Penalty(outside, temps);
    EXPECT_GE(c_in, last_in) << "t = " << t;  // saturates at 1 in double
    EXPECT_LE(c_out, last_out) << "t = " << t;
    last_in = c_in;
    last_out = c_out;
    // The forward pass shows the same value and its layers.
    const nn_sa::NetworkValues v = net.Forward(deep, temps);
    EXPECT_DOUBLE_EQ(v.penalty, c_in);
    EXPECT_DOUBLE_EQ(v.interlayer_input[0], p.solid->face(0).Value(deep));
    EXPECT_NEAR(v.output_input, v.interlayer_output.sum() - 2.5, 1e-15);
  }
  EXPECT_GT(last_in, 0.99);
  EXPECT_LT(last_out, 0.01);
  EXPECT_TRUE(net.Inside(deep));
  EXPECT_FALSE(net.Inside(outside));
}

TEST(NnSaNetwork, PenaltyGradientMatchesCentralDifferences) {
  const Problem p = LoadProblem(testing::SourcePath("problems/middle.json"));
  const PenaltyNetwork net(*p.solid);
  const Temperatures t = Uniform(p.solid->num_faces(), 0.4, 0.3);
  for (const Vec3& x :
       {Vec3(0.5, 0.1, 1.0), Vec3(0.95, -0.05, 2.0), Vec3(0.2, 0.3, 0.4)}) {
    const Vec3 g = net.PenaltyGradient(x, t);
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      Vec3 a = x, b = x;
      a[k] += h;
      b[k] -= h;
      const double fd = (net.Penalty(a, t) - net.Penalty(b, t)) / (2 * h);
      EXPECT_NEAR(g[k], fd, 1e-6 * (1.0 + std::abs(fd)));
    }
  }
}

// PenaltyStiffness is the PSD part of d2C/dp2: the central-difference
// Hessian of PenaltyGradient with its negative eigenvalues set to zero.
TEST(NnSaNetwork, PenaltyStiffnessIsThePsdPartOfTheHessian) {
  const Problem p = LoadProblem(testing::SourcePath("problems/middle.json"));
  const PenaltyNetwork net(*p.solid);
  const Temperatures t = Uniform(p.solid->num_faces(), 0.4, 0.3);
  for (const Vec3& x : {Vec3(0.5, 0.1, 1.0), Vec3(0.95, -0.05, 2.0),
                        Vec3(0.2, 0.3, 0.4), Vec3(0.99, 0.0, 0.02)}) {
    Mat3 fd;
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Vec3 a = x, b = x;
      a[k] += h;
      b[k] -= h;
      fd.col(k) =
          (net.PenaltyGradient(a, t) - net.PenaltyGradient(b, t)) / (2 * h);
    }
    const Mat3 sym = 0.5 * (fd + fd.transpose());
    Eigen::SelfAdjointEigenSolver<Mat3> eig(sym);
    const Mat3 psd = eig.eigenvectors() *
                     eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
                     eig.eigenvectors().transpose();
    const Mat3 k = net.PenaltyStiffness(x, t);
    EXPECT_LT((k - psd).cwiseAbs().maxCoeff(), 1e-5 * (1.0 + psd.norm()))
        << x.transpose();
    Eigen::SelfAdjointEigenSolver<Mat3> keig(k);
    EXPECT_GE(keig.eigenvalues().minCoeff(), -1e-12);
  }
}

TEST(NnSaDynamics, EnergyGradientMatchesCentralDifferences) {
  const Problem p = LoadProblem(testing::SourcePath("problems/middle.json"));
  const PenaltyNetwork net(*p.solid);
  const nn_sa::PathDynamics dyn(net, 1.0, 0.5);
  const Temperatures t = Uniform(p.solid->num_faces(), 0.5, 0.2);
  Path path = StraightLinePath(p);
  for (Eigen::Index i = 1; i + 1 < path.rows(); ++i) {
    path(i, 0) += 0.03 * std::sin(1.7 * i);  // not a straight line
    path(i, 1) += 0.02 * std::cos(0.9 * i);
  }
  Path grad(path.rows(), 3);
  dyn.EnergyGradient(path, t, grad);
  for (Eigen::Index i = 1; i + 1 < path.rows(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double h = 1e-6;
      Path a = path, b = path;
      a(i, k) += h;
      b(i, k) -= h;
      const double fd =
          (dyn.Energy(a, t).total - dyn.Energy(b, t).total) / (2 * h);
      EXPECT_NEAR(grad(i, k), fd, 1e-6 * (1.0 + std::abs(fd)))
          << "waypoint " << i << " axis " << k;
    }
  }
}

TEST(NnSaDynamics, Eq11IsTheGradientFlowAndEq12TheLengthFlow) {
  const Problem p = Cylinder(0.95, 0.6 * M_PI);
  const PenaltyNetwork net(*p.solid);
  const nn_sa::PathDynamics dyn(net, 1.5, 0.5);
  const Temperatures t = Uniform(3, 0.5, 0.5);
  const Path path = StraightLinePath(p);
  const int n = static_cast<int>(path.rows());
  Path grad(n, 3), v11(n, 3), v12(n, 3);
  dyn.EnergyGradient(path, t, grad);
  std::vector<nn_sa::WaypointRule> rules(n, nn_sa::WaypointRule::kEq11);
  dyn.Velocity(path, t, rules, v11);
  rules.assign(n, nn_sa::WaypointRule::kEq12);
  dyn.Velocity(path, t, rules, v12);
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 lap =
        2.0 *
        (2.0 * path.row(i) - path.row(i - 1) - path.row(i + 1)).transpose();
    EXPECT_LT((v11.row(i) + 1.5 * grad.row(i)).norm(), 1e-12);
    EXPECT_LT((v12.row(i).transpose() + 0.5 * lap).norm(), 1e-12);
  }
  EXPECT_EQ(v11.row(0).norm(), 0.0);  // the ends are fixed
  EXPECT_EQ(v11.row(n - 1).norm(), 0.0);
}

// Eq. 10: dE/dt = -eta_1 sum |dE/dP_i|^2 <= 0 at a fixed temperature.
TEST(NnSaDynamics, EnergyDoesNotIncreaseAlongTheFlowAtFixedTemperature) {
  for (const char* part : {"root", "middle", "tip"}) {
    const Problem p = LoadProblem(
        testing::SourcePath(std::string("problems/") + part + ".json"));
    const PenaltyNetwork net(*p.solid);
    const nn_sa::PathDynamics dyn(net, 1.0, 0.5);
    const Temperatures t = Uniform(p.solid->num_faces(), 0.3, 0.3);
    std::vector<nn_sa::WaypointRule> rules(p.num_waypoints,
                                           nn_sa::WaypointRule::kEq11);
    Path path = StraightLinePath(p);
    nn_sa::Rk4Integrator rk4;
    const nn_sa::PathRhs f = [&](const Eigen::Ref<const Path>& x,
                                 Eigen::Ref<Path> v) {
      dyn.Velocity(x, t, rules, v);
    };
    double e = dyn.Energy(path, t).total;
    const double e0 = e;
    for (int k = 0; k < 300; ++k) {
      rk4.Advance(f, 1e-3, &path);
      const double next = dyn.Energy(path, t).total;
      EXPECT_LE(next, e + 1e-12) << part << " step " << k;
      e = next;
    }
    EXPECT_LT(e, e0) << part;  // it does move
  }
}

TEST(NnSaSchedule, FormulasMatchTheirClosedForms) {
  nn_sa::ScheduleParams s;
  for (double t : {1.0, 2.0, 10.0, 100.0}) {
    s.kind = nn_sa::ScheduleKind::kBoltzmann;
    EXPECT_DOUBLE_EQ(nn_sa::ScheduleFactor(s, t), 1.0 / std::log(1.0 + t));
    s.kind = nn_sa::ScheduleKind::kCauchy;
    EXPECT_DOUBLE_EQ(nn_sa::ScheduleFactor(s, t), 1.0 / (1.0 + t));
    s.kind = nn_sa::ScheduleKind::kIngber;
    s.ingber_c = 0.7;
    s.ingber_dim = 4.0;
    EXPECT_NEAR(nn_sa::ScheduleFactor(s, t), std::exp(-0.7 * std::pow(t, 0.25)),
                1e-15);
    s.kind = nn_sa::ScheduleKind::kGeometric;
    s.geometric_a = 0.9;
    EXPECT_NEAR(nn_sa::ScheduleFactor(s, t), std::pow(0.9, t), 1e-15);
    s.kind = nn_sa::ScheduleKind::kWeighted;
    s.alpha = 0.36;
    EXPECT_NEAR(nn_sa::ScheduleFactor(s, t),
                0.36 / std::log(1.0 + t) + 0.64 / (1.0 + t), 1e-15);
  }
  // Eq. 13's ends are the two schedules it averages.
  nn_sa::ScheduleParams w, b, c;
  w.kind = nn_sa::ScheduleKind::kWeighted;
  b.kind = nn_sa::ScheduleKind::kBoltzmann;
  c.kind = nn_sa::ScheduleKind::kCauchy;
  w.alpha = 1.0;
  EXPECT_DOUBLE_EQ(nn_sa::ScheduleFactor(w, 7.0),
                   nn_sa::ScheduleFactor(b, 7.0));
  w.alpha = 0.0;
  EXPECT_DOUBLE_EQ(nn_sa::ScheduleFactor(w, 7.0),
                   nn_sa::ScheduleFactor(c, 7.0));
  // Larger alpha: slower cooling ("increase alpha to reduce the speed").
  w.alpha = 0.2;
  const double slow_lo = nn_sa::ScheduleFactor(w, 50.0);
  w.alpha = 0.8;
  EXPECT_GT(nn_sa::ScheduleFactor(w, 50.0), slow_lo);
  // T_0 and T_m scale with beta_0 and beta_m.
  Temperatures temps = Uniform(2, 0, 0);
  nn_sa::FillTemperatures(c, 3.0, 2.0, Eigen::Vector2d(0.5, 4.0), &temps);
  EXPECT_DOUBLE_EQ(temps.output, 0.5);
  EXPECT_DOUBLE_EQ(temps.faces[0], 0.125);
  EXPECT_DOUBLE_EQ(temps.faces[1], 1.0);
  EXPECT_THROW(nn_sa::ScheduleFromName("fast"), InputError);
}

TEST(NnSaAlpha, InUnitIntervalAndMonotoneInCurvatureVariation) {
  EXPECT_DOUBLE_EQ(nn_sa::CurvatureAlpha({{0, 0, 1}, {0, 0, 1}}, 2.0), 0.0);
  double last = -1.0;
  for (double radius : {8.0, 4.0, 2.0, 1.0, 0.5, 0.25}) {
    const Problem p = Cylinder(radius, 0.5 * M_PI, 2.0);
    // Same length scale for every radius: only the variation changes.
    std::vector<CurvatureRange> ranges;
    for (int m = 0; m < p.solid->num_faces(); ++m) {
      ranges.push_back(p.solid->FaceCurvatureRange(m));
    }
    const double a = nn_sa::CurvatureAlpha(ranges, 1.0);
    EXPECT_GE(a, 0.0);
    EXPECT_LE(a, 1.0);
    EXPECT_GT(a, last) << "radius " << radius;
    last = a;
    const double from_problem = nn_sa::CurvatureAlpha(p);
    EXPECT_GE(from_problem, 0.0);
    EXPECT_LE(from_problem, 1.0);
  }
  // A wider variation on one face raises alpha; sign does not matter.
  EXPECT_GT(nn_sa::CurvatureAlpha({{-0.5, 0.5, 1}}, 1.0),
            nn_sa::CurvatureAlpha({{0.0, 0.5, 1}}, 1.0));
  // alpha_form=sum drops the 1/M: D is M times the mean's.
  const std::vector<CurvatureRange> two = {{0.0, 0.5, 1}, {0.0, 0.0, 1}};
  EXPECT_DOUBLE_EQ(nn_sa::CurvatureAlpha(two, 2.0, nn_sa::AlphaForm::kSum),
                   1.0 / 2.0);
  EXPECT_DOUBLE_EQ(nn_sa::CurvatureAlpha(two, 2.0), 0.5 / 1.5);
  // The default parts (docs/nn_sa.md): mean root 0.318, middle 0.102;
  // sum root 0.583, middle 0.405.
  const Problem middle =
      LoadProblem(testing::SourcePath("problems/middle.json"));
  EXPECT_NEAR(nn_sa::CurvatureAlpha(middle), 0.102, 0.001);
  EXPECT_NEAR(nn_sa::CurvatureAlpha(middle, nn_sa::AlphaForm::kSum), 0.405,
              0.001);
  EXPECT_DOUBLE_EQ(nn_sa::AlphaPreset("root"), 0.36);
  EXPECT_DOUBLE_EQ(nn_sa::AlphaPreset("middle"), 0.57);
  EXPECT_DOUBLE_EQ(nn_sa::AlphaPreset("tip"), 0.59);
  EXPECT_THROW(nn_sa::AlphaPreset("hub"), InputError);
}

TEST(NnSaIntegrator, Rk4OnALinearFlow) {
  // dx/dt = -x: RK4's one-step factor is the Taylor polynomial of exp(-h).
  const nn_sa::PathRhs f = [](const Eigen::Ref<const Path>& x,
                              Eigen::Ref<Path> v) { v = -x; };
  Path x = Path::Ones(3, 3);
  nn_sa::Rk4Integrator rk4;
  const double h = 0.1;
  rk4.Advance(f, h, &x);
  const double taylor = 1 - h + h * h / 2 - h * h * h / 6 + h * h * h * h / 24;
  EXPECT_NEAR(x(1, 2), taylor, 1e-15);
  EXPECT_EQ(rk4.evaluations(), 4);
  // Sub-steps: two half steps equal two separate Advance calls.
  Path s1 = Path::Ones(3, 3), s2 = Path::Ones(3, 3);
  nn_sa::Rk4Integrator halves(2), single;
  halves.Advance(f, h, &s1);
  single.Advance(f, h / 2, &s2);
  single.Advance(f, h / 2, &s2);
  EXPECT_EQ(s1, s2);
  EXPECT_EQ(halves.evaluations(), 8);
}

TEST(NnSaOptions, BadValuesNameTheirField) {
  const Problem p = Cylinder(0.95, 0.5 * M_PI);
  const std::unique_ptr<Solver> solver = MakeSolver("nn_sa");
  auto expect_field = [&](const std::map<std::string, std::string>& set,
                          const std::string& field) {
    try {
      const SolveRequest r = BuildRequest(p, *solver, set);
      solver->Solve(p, r);
      ADD_FAILURE() << "no error for " << field;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field);
    }
  };
  expect_field({{"nn_sa.schedule", "fast"}}, "nn_sa.schedule");
  expect_field({{"nn_sa.eta2", "2"}}, "nn_sa.eta2");
  expect_field({{"nn_sa.alpha", "1.5"}}, "nn_sa.alpha");
  expect_field({{"nn_sa.beta0", "-1"}}, "nn_sa.beta0");
  expect_field({{"nn_sa.stepsize", "1"}}, "nn_sa.stepsize");
  expect_field({{"nn_sa.integrator", "euler"}}, "nn_sa.integrator");
}

// Issue 3's acceptance on cylinders with |dtheta| up to 0.8 pi.
TEST(NnSaAcceptance, CylindersConvergeNearTheClosedFormOptimum) {
  for (double radius : {0.95, 0.6}) {
    for (double dtheta : {0.2, 0.4, 0.6, 0.8, -0.8}) {
      const Problem p = Cylinder(radius, dtheta * M_PI, 2.0, 22);
      const SolveResult r = SolveNnSa(p);
      const double optimum =
          CylinderOptimalEnergy(radius, dtheta * M_PI, 2.0, 22);
      SCOPED_TRACE("R = " + std::to_string(radius) +
                   ", dtheta = " + std::to_string(dtheta) + " pi");
      EXPECT_EQ(r.status, SolveStatus::kConverged);
      EXPECT_LE(r.metrics.max_penetration, 0.01 * radius);
      EXPECT_NEAR(r.metrics.energy / optimum, 1.0, 0.05);
    }
  }
}

TEST(NnSaAcceptance, RootPartAgainstTheClosedForm) {
  const Problem p = LoadProblem(testing::SourcePath("problems/root.json"));
  const SolveResult r = SolveNnSa(p);
  const double radius = p.solid->parameters().at("radius").get<double>();
  const double dtheta =
      std::atan2(p.goal.y(), p.goal.x()) - std::atan2(p.start.y(), p.start.x());
  const double optimum = CylinderOptimalEnergy(
      radius, dtheta, p.goal.z() - p.start.z(), p.num_waypoints);
  EXPECT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_LE(r.metrics.max_penetration, 0.01 * radius);
  EXPECT_NEAR(r.metrics.energy / optimum, 1.0, 0.05);
}

// Middle and tip: no closed form. The optimum is the Ipopt backend's; a
// second, independent yardstick is projected descent on E_l over the
// outside set, warm-started from nn_sa's own path (a feasible local optimum
// in the same homotopy class). Both must agree with each other to 0.5%.
// The smallest radius of curvature along the path is 1 / max |k| over the
// faces the path comes within 1 cm of.
double SmallestRadiusAlongPath(const Problem& p, const Path& path) {
  double k_max = 0.0;
  for (Eigen::Index i = 0; i < path.rows(); ++i) {
    const Vec3 x = path.row(i).transpose();
    for (int m = 0; m < p.solid->num_faces(); ++m) {
      Vec3 q;
      if (!p.solid->face(m).NearestSurfacePoint(x, &q)) continue;
      if ((q - x).norm() > 0.01) continue;
      const Eigen::Vector2d k = PrincipalCurvatures(p.solid->face(m), q);
      k_max = std::max(k_max, std::max(std::abs(k[0]), std::abs(k[1])));
    }
  }
  return k_max > 0.0 ? 1.0 / k_max : std::numeric_limits<double>::infinity();
}

void ExpectPartAcceptance(const std::string& part,
                          const std::map<std::string, std::string>& set,
                          double bound = 0.05) {
  const Problem p =
      LoadProblem(testing::SourcePath("problems/" + part + ".json"));
  const SolveResult r = SolveNnSa(p, set);
  EXPECT_EQ(r.status, SolveStatus::kConverged) << part;
  const double radius = SmallestRadiusAlongPath(p, r.waypoints);
  EXPECT_LE(r.metrics.max_penetration, 0.01 * radius) << part;
  const std::unique_ptr<Solver> ipopt = MakeSolver("ipopt");
  const SolveResult best = ipopt->Solve(p, BuildRequest(p, *ipopt, {}));
  ASSERT_TRUE(IsSuccess(best.status)) << part;
  EXPECT_GE(r.metrics.energy, best.metrics.energy * (1.0 - 1e-9)) << part;
  EXPECT_LE(r.metrics.energy, best.metrics.energy * (1.0 + bound)) << part;
  const Path ref = nn_sa::ProjectedDescentReference(p, r.waypoints);
  const Metrics ref_metrics = ComputeMetrics(*p.solid, ref);
  EXPECT_LE(ref_metrics.max_penetration, 1e-9) << part;
  EXPECT_NEAR(ref_metrics.energy / best.metrics.energy, 1.0, 0.005) << part;
}

TEST(NnSaAcceptance, TipPartAgainstIpopt) { ExpectPartAcceptance("tip", {}); }

// The middle part at its defaults (the paper's alpha 0.57, step 0.05 from
// its file, ode45): measured +6.4 % over Ipopt's optimum; the bound is the
// issue's 10 %.
TEST(NnSaAcceptance, MiddlePartAtItsDefaults) {
  ExpectPartAcceptance("middle", {}, 0.10);
}

// Why eq. 14's alpha fails on the middle part (docs/nn_sa.md): at alpha =
// 0.10 the temperatures fall so fast that a waypoint left midway between the
// suction and pressure faces, where their pushes cancel, is deeper than the
// sigmoid's width and feels no penalty gradient. Integrated as ode45 does,
// Step two never ends; RK4 with one step per loop only gets out by going
// unstable.
TEST(NnSaAcceptance, MiddleStepTwoStallsAtEq14Alpha) {
  Problem p = LoadProblem(testing::SourcePath("problems/middle.json"));
  p.options = nlohmann::json::object();
  const SolveResult r =
      SolveNnSa(p, {{"nn_sa.step", "0.05"}, {"max_iterations", "2000"}});
  EXPECT_EQ(r.details.at("alpha_source").get<std::string>(), "eq14");
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_EQ(r.details.at("solver_status"), "iteration_limit");
  EXPECT_EQ(r.details.at("step_two_loops").get<int>(), -1);
  EXPECT_GE(r.metrics.max_penetration, 0.1);
}

// With alpha = 0.3 Step two ends in 5 loops, and what remains is RK4's
// instability in Step three: one step per loop chatters to the loop cap
// (E_l +85%), the stability step control converges (measured +2.25%,
// 965 loops, no penetration). The optimum is the Ipopt backend's.
TEST(NnSaAcceptance, MiddlePartWithStabilityControlAndAlpha03) {
  const double optimum = 0.3254530197819;
  const Problem p = LoadProblem(testing::SourcePath("problems/middle.json"));
  const SolveResult r = SolveNnSa(
      p, {{"nn_sa.reading", "rk4-stability"}, {"nn_sa.alpha", "0.3"}});
  EXPECT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_LE(r.metrics.max_penetration, 1e-9);
  EXPECT_GE(r.metrics.energy, optimum * (1.0 - 1e-9));
  EXPECT_LE(r.metrics.energy, 1.03 * optimum);
  const SolveResult one_step = SolveNnSa(p, {{"nn_sa.reading", "rk4"},
                                             {"nn_sa.alpha", "0.3"},
                                             {"max_iterations", "3000"}});
  EXPECT_EQ(one_step.status, SolveStatus::kIterationLimit);
}

}  // namespace
}  // namespace bladepath
