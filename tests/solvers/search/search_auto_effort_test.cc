// search.strategy=auto bounds the branch and bound's effort by a count of
// Newton steps (solvers/search/global_strategy.cc): on a cambered segment
// whose proof does not close, the solve stops at that count with the bound
// it reached, the same on every run, and keeps the local solver's path.

#include <gtest/gtest.h>

#include <string>

#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath::search {
namespace {

using bladepath::testing::SolveWith;

// Cross-check seed 10, middle9, on_surface: the proof's gap stays about
// 2.5 % for 200000 nodes (docs/certify.md, "What is not done").
Problem OpenGapSegment() {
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

TEST(AutoEffort, OpenGapStopsAtTheNewtonStepLimitReproducibly) {
  const Problem p = OpenGapSegment();
  const SolveResult local =
      SolveWith("ipopt", p, {{"search.strategy", "none"}});
  ASSERT_TRUE(IsSuccess(local.status));
  const SolveResult a = SolveWith("ipopt", p);
  const SolveResult b = SolveWith("ipopt", p);
  ASSERT_TRUE(IsSuccess(a.status));
  ASSERT_TRUE(a.details.contains("search_global"));
  const nlohmann::json& record = a.details["search_global"];
  EXPECT_EQ(record["status"], "time_limit");
  EXPECT_EQ(record["reason"], "Newton step limit reached");
  // The bound is the proof's, below the path, with the gap still open.
  const double e = a.metrics.energy;
  EXPECT_EQ(a.lower_bound_method, "global_branch_and_bound");
  EXPECT_LT(a.lower_bound, e);
  EXPECT_GT((e - a.lower_bound) / e, 1e-3);
  // No worse than the local solver alone.
  EXPECT_LE(e, local.metrics.energy * (1 + 1e-12));
  // A count of steps, not time: the second run is the same.
  EXPECT_EQ(record["nodes"], b.details["search_global"]["nodes"]);
  EXPECT_EQ(a.lower_bound, b.lower_bound);
  EXPECT_EQ(a.waypoints, b.waypoints);
}

}  // namespace
}  // namespace bladepath::search
