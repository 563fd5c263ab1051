// Which way round the part the path goes where the chord cuts deep: the
// branch and bound finds the lower way round that the local solves miss
// (docs/cut_search.md §0), on the real backends.
#include <gtest/gtest.h>

#include <string>

#include "problems/problem.h"
#include "problems/solver.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// Cross-check seed 2, middle0-outside: start on the suction side, goal on
// the pressure side. The discrete program's coarse path and every re-solve
// of the first stages and the cut search go round the trailing edge; the
// path over the leading edge is 13 % lower.
Problem SeedTwoMiddleZero() {
  return ParseProblem(nlohmann::json::parse(R"({
    "name": "middle0-outside",
    "solid": {"type": "cambered_segment", "chord": 1.5804292156639497,
              "suction_rise": 0.19564064387107497,
              "pressure_drop": 0.28747507438109987,
              "pressure_sag": 0.05743456916935666, "z_min": 0.0, "z_max": 3.0},
    "start": [-0.17722425218656682, 0.18634300519571645, 0.9161045602017286],
    "goal": [-0.27975224112065217, -0.237205683517816, 2.47561001482861],
    "waypoints": 18, "feasibility": "outside"})"));
}

class WayRound : public ::testing::TestWithParam<std::string> {};

TEST_P(WayRound, TheProofFindsTheLowerWayRoundWhereTheChordCutsDeep) {
  const std::string backend = GetParam();
  const Problem problem = SeedTwoMiddleZero();
  const SolveResult without = testing::SolveWith(
      backend, problem,
      {{"search.strategy", "search"}, {"search.proof", "false"}});
  ASSERT_EQ(without.status, SolveStatus::kConverged);
  // Under the search strategy the proof search runs first: it reaches the
  // other way round's basin and proves it.
  const SolveResult proof =
      testing::SolveWith(backend, problem, {{"search.strategy", "search"}});
  ASSERT_EQ(proof.status, SolveStatus::kConverged);
  EXPECT_TRUE(proof.details.at("proof_search").at("certified").get<bool>());
  EXPECT_LT(proof.metrics.energy, 0.9 * without.metrics.energy);
  EXPECT_LE(proof.metrics.max_penetration, 1e-9);
  EXPECT_LE(proof.lower_bound, proof.metrics.energy);
  EXPECT_GE(proof.lower_bound, proof.metrics.energy * (1 - 1e-6));
  // The default (auto: the branch and bound on a cambered segment) too.
  const SolveResult global = testing::SolveWith(backend, problem);
  EXPECT_TRUE(IsSuccess(global.status));
  EXPECT_TRUE(global.details.contains("search_global"));
  EXPECT_LE(global.metrics.energy, proof.metrics.energy * (1 + 1e-9));
  EXPECT_LE(global.metrics.max_penetration, 1e-9);
  EXPECT_GE(global.lower_bound, global.metrics.energy * (1 - 1e-6));
}

INSTANTIATE_TEST_SUITE_P(Backends, WayRound,
                         ::testing::Values("ipopt", "ceres"));

TEST(WayRoundAgreement, BothBackendsReachTheSameWayRound) {
  const Problem problem = SeedTwoMiddleZero();
  const SolveResult ipopt = testing::SolveWith("ipopt", problem);
  const SolveResult ceres = testing::SolveWith("ceres", problem);
  EXPECT_NEAR(ceres.metrics.energy, ipopt.metrics.energy,
              1e-8 * ipopt.metrics.energy);
}

// A warm start has already chosen the way round: from the optimum the
// solve stays there.
TEST(WayRoundWarmStart, KeepsItsWayRound) {
  const Problem problem = SeedTwoMiddleZero();
  const SolveResult cold = testing::SolveWith("ipopt", problem);
  const SolveResult warm =
      testing::SolveWith("ipopt", problem, {}, cold.waypoints);
  EXPECT_NEAR(warm.metrics.energy, cold.metrics.energy,
              1e-9 * cold.metrics.energy);
}

}  // namespace
}  // namespace bladepath
