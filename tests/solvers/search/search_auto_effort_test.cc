// search.strategy=auto bounds the branch and bound's effort by a count of
// Newton steps (solvers/search/global_strategy.cc): a proof that cannot
// close stops at that count with the bound it reached, the same on every
// run, and keeps the local solver's path; the cross-check segment whose
// warm-started proof once ran to the time limit certifies within it.

#include <gtest/gtest.h>

#include <string>

#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath::search {
namespace {

using bladepath::testing::LoadPart;
using bladepath::testing::SolveWith;

// Cross-check seed 10, middle9, on_surface: with warm starts alone its
// proof stayed at a 2.5 % gap for 175000 nodes (docs/certify/not_done.md).
Problem Seed10Middle9() {
  return ParseProblem(nlohmann::json::parse(R"({
    "name": "middle9-on_surface",
    "solid": {"type": "cambered_segment", "chord": 1.5596569414847266,
              "suction_rise": 0.3347949264430454,
              "pressure_drop": 0.1834232100244375,
              "pressure_sag": 0.04824849588119459,
              "z_min": 0.0, "z_max": 3.0},
    "start": [-0.060370294579577335, 0.33309940745193334,
              0.6977236188011118],
    "goal": [0.12997399468512993, -0.13651003330433742, 2.118407035930096],
    "waypoints": 40, "feasibility": "on_surface"})"));
}

TEST(AutoEffort, Seed10SegmentCertifiesUnderTheDefault) {
  const Problem p = Seed10Middle9();
  for (const char* solver : {"ipopt", "ceres"}) {
    const SolveResult local =
        SolveWith(solver, p, {{"search.strategy", "none"}});
    const SolveResult r = SolveWith(solver, p);
    ASSERT_TRUE(IsSuccess(r.status)) << solver;
    ASSERT_TRUE(r.details.contains("search_global")) << solver;
    EXPECT_EQ(r.details["search_global"]["status"], "certified") << solver;
    const double e = r.metrics.energy;
    EXPECT_LE(r.lower_bound, e) << solver;
    EXPECT_LE((e - r.lower_bound) / e, 1e-6) << solver;
    // The bound holds for the local solver's own feasible path too.
    if (IsSuccess(local.status)) {
      EXPECT_LE(r.lower_bound, local.metrics.energy) << solver;
    }
  }
}

// A gap below rounding cannot be proven: the proof runs to the step limit.
TEST(AutoEffort, UnreachableGapStopsAtTheNewtonStepLimitReproducibly) {
  const Problem p = LoadPart("middle", "outside");
  const std::map<std::string, std::string> set = {{"search.gap", "1e-16"}};
  const SolveResult local =
      SolveWith("ipopt", p, {{"search.strategy", "none"}});
  const SolveResult a = SolveWith("ipopt", p, set);
  const SolveResult b = SolveWith("ipopt", p, set);
  ASSERT_TRUE(IsSuccess(a.status));
  ASSERT_TRUE(a.details.contains("search_global"));
  const nlohmann::json& record = a.details["search_global"];
  EXPECT_EQ(record["status"], "time_limit");
  EXPECT_EQ(record["reason"], "Newton step limit reached");
  const double e = a.metrics.energy;
  EXPECT_EQ(a.lower_bound_method, "global_branch_and_bound");
  EXPECT_LE(a.lower_bound, e);
  EXPECT_LE(e, local.metrics.energy * (1 + 1e-12));
  // A count of steps, not time: the second run is the same.
  EXPECT_EQ(record["nodes"], b.details["search_global"]["nodes"]);
  EXPECT_EQ(a.lower_bound, b.lower_bound);
  EXPECT_EQ(a.waypoints, b.waypoints);
}

}  // namespace
}  // namespace bladepath::search
