// The shared discrete searches (solvers/search/moves,
// solvers/search/discrete_program) on their own, and the agreement they buy
// between the constrained backends on random parts.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "problems/metrics.h"
#include "solvers/registry.h"
#include "solvers/search/discrete_program.h"
#include "solvers/search/moves.h"
#include "solvers/search/starts.h"
#include "tests/test_util.h"

namespace bladepath::search {
namespace {

constexpr double kPi = 3.14159265358979323846;

Problem Parse(const nlohmann::json& j) { return ParseProblem(j); }

// A thin elliptic cone; start and goal on its side at angles phi0, phi1.
nlohmann::json ConeJson(double a, double b, double apex, double phi0, double z0,
                        double phi1, double z1, int waypoints,
                        const std::string& feasibility) {
  auto point = [&](double phi, double z) {
    const double s = 1.0 - z / apex;
    return nlohmann::json::array(
        {a * s * std::cos(phi), b * s * std::sin(phi), z});
  };
  return {{"name", "cone"},
          {"solid",
           {{"type", "elliptic_cone"},
            {"semi_axis_a", a},
            {"semi_axis_b", b},
            {"apex_z", apex},
            {"z_min", 0.0},
            {"z_max", 3.5}}},
          {"start", point(phi0, z0)},
          {"goal", point(phi1, z1)},
          {"waypoints", waypoints},
          {"feasibility", feasibility}};
}

// A cambered middle segment; start on the suction face, goal on the pressure
// face, at chord fractions x0, x1 of the half chord.
nlohmann::json MiddleJson(double chord, double rise, double drop, double sag,
                          double x0, double z0, double x1, double z1,
                          int waypoints, const std::string& feasibility) {
  const double h = 0.5 * chord;
  const double r1 = (h * h + rise * rise) / (2 * rise);
  const double y1 = rise - r1;
  const double r2 = (h * h + sag * sag) / (2 * sag);
  const double y2 = -drop + sag - r2;
  const double xs = x0 * h, xp = x1 * h;
  return {{"name", "middle"},
          {"solid",
           {{"type", "cambered_segment"},
            {"chord", chord},
            {"suction_rise", rise},
            {"pressure_drop", drop},
            {"pressure_sag", sag},
            {"z_min", 0.0},
            {"z_max", 3.0}}},
          {"start", {xs, y1 + std::sqrt(r1 * r1 - xs * xs), z0}},
          {"goal", {xp, y2 + std::sqrt(r2 * r2 - xp * xp), z1}},
          {"waypoints", waypoints},
          {"feasibility", feasibility}};
}

// ------------------------------------------------------------ cut search

// On the cone (a 0.8, b 0.1, apex 6) of the tests below: five waypoints on
// each flat side, joined by one segment through the body.
Path JumpPath() {
  Path path(10, 3);
  for (int i = 0; i < 10; ++i) {
    const double z = 0.5 + 0.5 * i / 9.0;
    const double s = 1.0 - z / 6.0;
    const double phi = i < 5 ? 1.0 + 0.15 * i : -1.6 - 0.15 * (i - 5);
    path.row(i) << 0.8 * s * std::cos(phi), 0.1 * s * std::sin(phi), z;
  }
  return path;
}

TEST(CutSearch, FindsTheJumpAcrossAThinConeAndNoneOnACylinderWrap) {
  const Problem cone =
      Parse(ConeJson(0.8, 0.1, 6.0, 0.5, 0.5, kPi - 0.5, 1.0, 10, "outside"));
  Path path = JumpPath();
  EXPECT_EQ(CutSegments(cone, path), std::vector<int>{4});
  // retreat, advance, and a bridge from each side.
  const std::vector<CutMove> moves = CutMoves(cone, path);
  ASSERT_GE(moves.size(), 2u);
  EXPECT_EQ(moves[0].kind, "retreat");
  EXPECT_EQ(moves[0].moves.front().first, 4);
  EXPECT_EQ(moves[1].kind, "advance");
  EXPECT_EQ(moves[1].moves.front().first, 5);
  // A lone jump is also tried at either end: waypoints 5..8 onto P_4, or
  // 1..4 onto P_5.
  int to_goal = 0, to_start = 0;
  for (const CutMove& m : moves) {
    if (m.kind == "to_goal") {
      ++to_goal;
      ASSERT_EQ(m.moves.size(), 4u);
      EXPECT_EQ(m.moves.front().first, 5);
      EXPECT_EQ(m.moves.back().first, 8);
      EXPECT_EQ(m.moves.back().second, Vec3(path.row(4).transpose()));
    }
    if (m.kind == "to_start") {
      ++to_start;
      ASSERT_EQ(m.moves.size(), 4u);
      EXPECT_EQ(m.moves.front().first, 1);
      EXPECT_EQ(m.moves.front().second, Vec3(path.row(5).transpose()));
    }
  }
  EXPECT_EQ(to_goal, 1);
  EXPECT_EQ(to_start, 1);

  const Problem cylinder =
      Parse(testing::CylinderProblemJson(1.0, 2.0, 1.0, 20));
  const std::unique_ptr<Solver> ipopt = MakeSolver("ipopt");
  const SolveResult r =
      ipopt->Solve(cylinder, BuildRequest(cylinder, *ipopt, {}));
  EXPECT_TRUE(CutSegments(cylinder, r.waypoints).empty());
  EXPECT_TRUE(CornerSegments(cylinder, r.waypoints).empty());
}

TEST(CutSearch, KeepsOnlyMovesThatLowerTheEnergy) {
  const Problem cone =
      Parse(ConeJson(0.8, 0.1, 6.0, 0.5, 0.5, kPi - 0.5, 1.0, 10, "outside"));
  Path path = JumpPath();
  // A "re-solve" that reports the trial's own energy: only strict descents
  // may be accepted, and every accepted path is the trial that was scored.
  int accepted = 0;
  double last = PathEnergy(path);
  const CutSearchResult r = SearchCuts(
      cone, CutSearchSettings{}, PathEnergy(path), &path,
      [](Path* trial) { return PathEnergy(*trial); }, [&] { ++accepted; },
      [] { return false; });
  EXPECT_EQ(r.accepted, accepted);
  EXPECT_LE(r.energy, last);
  EXPECT_DOUBLE_EQ(r.energy, PathEnergy(path));
  for (double e : r.trial_energies) EXPECT_TRUE(std::isfinite(e));
  EXPECT_LE(r.trials, CutSearchSettings{}.max_trials);
}

// --------------------------------------------------------- discrete start

// With two free waypoints the program is a brute force over pairs: it must
// find exactly the best pair of candidates.
TEST(DiscreteStart, EqualsBruteForceOverTheSample) {
  const Problem p = Parse(testing::CylinderProblemJson(1.0, 2.5, 0.5, 4));
  DiscreteStartSettings s;
  s.margin = 10.0;  // keep every candidate
  const double bound = 10.0;
  const DiscreteStart d = DiscretePath(p, s, bound);
  ASSERT_TRUE(d.run);
  const std::vector<Vec3> sample = SampleBoundary(p, 4, s);
  ASSERT_FALSE(sample.empty());
  double best = std::numeric_limits<double>::infinity();
  for (const Vec3& a : sample) {
    for (const Vec3& b : sample) {
      best =
          std::min(best, (a - p.start).squaredNorm() + (b - a).squaredNorm() +
                             (p.goal - b).squaredNorm());
    }
  }
  EXPECT_NEAR(d.energy, best, 1e-12 * best);
  EXPECT_NEAR(PathEnergy(d.coarse), d.energy, 1e-12 * best);
  // Every sample point is on the boundary, so the path is feasible.
  const Metrics m = ComputeMetrics(*p.solid, d.coarse);
  EXPECT_LE(m.max_penetration, 1e-9);
}

// On a cylinder the program's path is within its sampling error of the
// closed form, never below it, and a denser sample comes closer.
TEST(DiscreteStart, NearTheClosedFormOnACylinder) {
  const Problem p = Parse(testing::CylinderProblemJson(0.95, 2.8, 1.0, 13));
  double exact = 0.0;
  ASSERT_TRUE(ClosedFormOptimalEnergy(p, &exact));
  const DiscreteStart d = DiscretePath(p, DiscreteStartSettings{}, 2 * exact);
  ASSERT_TRUE(d.run);
  EXPECT_EQ(d.waypoints, 13);
  EXPECT_EQ(d.path.rows(), 13);
  EXPECT_GE(d.energy, exact * (1 - 1e-12));
  EXPECT_LE(d.energy, exact * 1.08) << (d.energy / exact - 1);
  DiscreteStartSettings dense;
  dense.directions = 96;
  dense.lines_per_segment = 8;
  dense.max_candidates = 4000;
  const DiscreteStart fine = DiscretePath(p, dense, 2 * exact);
  ASSERT_TRUE(fine.run);
  EXPECT_GE(fine.energy, exact * (1 - 1e-12));
  EXPECT_LT(fine.energy, d.energy);
  EXPECT_LE(fine.energy, exact * 1.02) << (fine.energy / exact - 1);
}

// Near-antipodal on a cylinder the two ways round are both offered, the
// second passing the other side of the chord at the middle waypoint.
TEST(DiscreteStart, OffersTheOtherWayRound) {
  const Problem p =
      Parse(testing::CylinderProblemJson(1.0, 0.95 * kPi, 0.5, 13));
  double exact = 0.0;
  ASSERT_TRUE(ClosedFormOptimalEnergy(p, &exact));
  const std::vector<DiscreteStart> paths =
      DiscretePaths(p, DiscreteStartSettings{}, 1.5 * exact);
  ASSERT_EQ(paths.size(), 2u);
  const Vec3 chord = p.goal - p.start;
  const Vec3 c = p.start + 0.5 * chord;
  const Vec3 first = paths[0].coarse.row(6).transpose() - c;
  const Vec3 second = paths[1].coarse.row(6).transpose() - c;
  EXPECT_LT(first.dot(second), 0.0);
  EXPECT_LE(paths[0].energy, paths[1].energy);
  for (const DiscreteStart& d : paths) {
    EXPECT_LE(ComputeMetrics(*p.solid, d.coarse).max_penetration, 1e-9);
    EXPECT_GE(d.energy, exact * (1 - 1e-12));
  }
}

// The program's inner minimum gives the same value and index to the bit on
// its AVX2 path as on the plain one: counts round the lane widths, ties
// (repeated scores) and a least score in the remainder.
TEST(DiscreteStart, VectorisedLeastScoreEqualsThePlainLoop) {
  if (!internal::VectorisedLeastScore()) {
    GTEST_SKIP() << "this CPU has no AVX2: only the plain loop runs";
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int ties = 0;
  for (int count = 1; count <= 41; ++count) {
    for (int round = 0; round < 20; ++round) {
      std::vector<double> offset(count), x(count), y(count), z(count);
      for (int a = 0; a < count; ++a) {
        offset[a] = 3.0 + u(rng);
        x[a] = u(rng);
        y[a] = u(rng);
        z[a] = u(rng);
      }
      // Copies of one candidate tie exactly; the plain loop takes the first.
      if (count > 2 && round % 2 == 0) {
        const int from = static_cast<int>(rng() % count);
        const int to = static_cast<int>(rng() % count);
        offset[to] = offset[from] - 0.5;
        x[to] = x[from];
        y[to] = y[from];
        z[to] = z[from];
        offset[from] -= 0.5;
        ties += from != to;
      }
      const Vec3 q(u(rng), u(rng), u(rng));
      double plain = 0.0, fast = 0.0;
      const int a_plain =
          internal::LeastScore(offset.data(), x.data(), y.data(), z.data(),
                               count, q, &plain, /*portable=*/true);
      const int a_fast = internal::LeastScore(offset.data(), x.data(), y.data(),
                                              z.data(), count, q, &fast);
      ASSERT_EQ(a_fast, a_plain) << "count " << count << " round " << round;
      ASSERT_EQ(fast, plain) << "count " << count << " round " << round;
    }
  }
  EXPECT_GT(ties, 100);
}

TEST(DiscreteStart, NotRunAboveItsWaypointCap) {
  const Problem p = Parse(testing::CylinderProblemJson(1.0, 2.0, 1.0, 500));
  EXPECT_FALSE(DiscretePath(p, DiscreteStartSettings{}, 10.0).run);
}

// ------------------------------------------------ agreement of backends

// Random thin cones and middle segments (fixed seed), both modes: Ipopt and
// Ceres, judged by the shared metrics, must both be feasible and converged,
// and neither may be more than 1e-8 relative above the other.
// scripts/cross_check.py runs a larger sample and reports the cases where
// they still differ (docs/cut_search.md).
TEST(BackendAgreement, RandomConesAndMiddles) {
  std::mt19937 rng(20261213);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng()) / 4294967296.0);
  };
  const std::unique_ptr<Solver> ipopt = MakeSolver("ipopt");
  const std::unique_ptr<Solver> ceres = MakeSolver("ceres");
  int cases = 0;
  for (int k = 0; k < 12; ++k) {
    nlohmann::json j;
    const int n = 10 + 10 * (k % 3);
    const std::string mode = k % 2 == 0 ? "outside" : "on_surface";
    if (k < 6) {
      const double phi0 = uniform(-kPi, kPi);
      j = ConeJson(uniform(0.3, 1.0), uniform(0.05, 0.3), uniform(4, 8), phi0,
                   uniform(0.1, 1.0), phi0 + uniform(0.5, 3.0),
                   uniform(2.0, 3.4), n, mode);
    } else {
      const double drop = uniform(0.05, 0.35);
      j = MiddleJson(uniform(1.5, 2.5), uniform(0.15, 0.35), drop,
                     uniform(0.02, 0.05), uniform(-0.8, 0.8), uniform(0.3, 1.2),
                     uniform(-0.8, 0.8), uniform(1.8, 2.7), n, mode);
    }
    SCOPED_TRACE(j.dump());
    const Problem p = Parse(j);
    const SolveResult a = ipopt->Solve(p, BuildRequest(p, *ipopt, {}));
    const SolveResult b = ceres->Solve(p, BuildRequest(p, *ceres, {}));
    for (const SolveResult* r : {&a, &b}) {
      EXPECT_EQ(r->status, SolveStatus::kConverged);
      EXPECT_LE(r->metrics.max_penetration, 1e-9);
      if (mode == "on_surface") {
        EXPECT_LE(r->metrics.max_surface_gap, 1e-9);
      }
    }
    const double best = std::min(a.metrics.energy, b.metrics.energy);
    EXPECT_LE(a.metrics.energy, best * (1 + 1e-8)) << "ipopt above ceres";
    EXPECT_LE(b.metrics.energy, best * (1 + 1e-8)) << "ceres above ipopt";
    ++cases;
  }
  EXPECT_EQ(cases, 12);
}

// ---- search.strategy=none: the local solver alone -------------------------

SolveResult SolveWith(const Problem& problem, const std::string& name,
                      const std::map<std::string, std::string>& set) {
  const std::unique_ptr<Solver> solver = MakeSolver(name);
  return solver->Solve(problem, BuildRequest(problem, *solver, set));
}

// The local solver alone starts from the straight line and runs none of the
// shared searches; what it reaches on the root cylinder is still feasible
// and no lower than the closed-form optimum the default strategy reaches.
TEST(SearchStrategyNone, LocalSolverAloneFromTheStraightLine) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/root.json"));
  double optimum = 0.0;
  ASSERT_TRUE(ClosedFormOptimalEnergy(problem, &optimum));
  for (const std::string name : {"ipopt", "ceres"}) {
    const SolveResult alone =
        SolveWith(problem, name, {{"search.strategy", "none"}});
    ASSERT_TRUE(IsSuccess(alone.status)) << name << alone.details.dump();
    EXPECT_LE(alone.metrics.max_penetration, 1e-9) << name;
    EXPECT_GE(alone.metrics.energy, optimum * (1.0 - 1e-9)) << name;
    EXPECT_EQ(alone.details.at("init"), "straight") << name;
    EXPECT_EQ(alone.details.at("cut_search").at("trials"), 0) << name;
    EXPECT_FALSE(alone.details.at("discrete_start").at("run").get<bool>())
        << name;
    const SolveResult with = SolveWith(problem, name, {});
    EXPECT_NEAR(with.metrics.energy, optimum, 1e-8 * optimum) << name;
  }
  const SolveResult ceres =
      SolveWith(problem, "ceres", {{"search.strategy", "none"}});
  EXPECT_EQ(ceres.details.at("boundary_shifts"), 0);
  EXPECT_FALSE(ceres.details.contains("multistart"));
}

TEST(SearchStrategyNone, OptionIsCheckedForEverySolver) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/root.json"));
  // A solver without the shared search is its local method alone already.
  for (const std::string name : {"nn_sa", "straight", "ceres_energy"}) {
    const std::unique_ptr<Solver> solver = MakeSolver(name);
    EXPECT_NO_THROW(
        BuildRequest(problem, *solver, {{"search.strategy", "none"}}))
        << name;
    try {
      BuildRequest(problem, *solver, {{"search.cut_search", "false"}});
      ADD_FAILURE() << name << " accepted search.cut_search";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "search.cut_search") << name;
    }
  }
  const std::unique_ptr<Solver> ipopt = MakeSolver("ipopt");
  EXPECT_THROW(BuildRequest(problem, *ipopt, {{"search.strategy", "some"}}),
               InputError);
  EXPECT_THROW(BuildRequest(problem, *ipopt, {{"search.unknown", "1"}}),
               InputError);
}

// Ceres's energy mode is a solver of its own; ceres no longer has a mode.
TEST(CeresEnergySolver, RegisteredApart) {
  const std::vector<std::string> names = SolverNames();
  EXPECT_NE(std::find(names.begin(), names.end(), "ceres_energy"), names.end());
  const Problem problem = LoadProblem(testing::SourcePath("problems/tip.json"));
  const std::unique_ptr<Solver> ceres = MakeSolver("ceres");
  EXPECT_THROW(BuildRequest(problem, *ceres, {{"ceres.mode", "energy"}}),
               InputError);
  const SolveResult r = SolveWith(problem, "ceres_energy", {});
  EXPECT_EQ(r.details.at("mode"), "energy");
  EXPECT_EQ(r.details.at("init"), "straight");
}

}  // namespace
}  // namespace bladepath::search
