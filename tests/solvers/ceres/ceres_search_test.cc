// The searches the Ceres backend runs over its refinement: settled-result
// reuse and merged multi-start finalists, each judged
// against the same solve with the option off (the defaults: ceres_test.cc).
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "problems/problem.h"
#include "problems/solver.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// The file's problem solved with the defaults (`on`) and with the option
// `key` false (`off`); both are expected to converge.
struct OnAndOff {
  SolveResult on, off;
};
OnAndOff SolveWithAndWithout(const char* file, const std::string& key) {
  const Problem problem = LoadProblem(testing::SourcePath(file));
  // The heuristic searches themselves: the proof that would skip them off.
  OnAndOff out{testing::SolveWith(
                   "ceres", problem,
                   {{"search.strategy", "search"}, {"search.proof", "false"}}),
               testing::SolveWith("ceres", problem,
                                  {{"search.strategy", "search"},
                                   {"search.proof", "false"},
                                   {key, "false"}})};
  EXPECT_EQ(out.on.status, SolveStatus::kConverged);
  EXPECT_EQ(out.off.status, SolveStatus::kConverged);
  return out;
}

// Reusing a settled result where a search trial reaches its assignment must
// not change what the searches find, only what they cost.
TEST(CeresSettledReuse, SameOptimumFewerIterations) {
  for (const char* file :
       {"problems/middle.json", "problems/extra/middle-on_surface.json",
        "problems/extra/middle-flatback.json"}) {
    SCOPED_TRACE(file);
    const auto [reused, full] =
        SolveWithAndWithout(file, "search.reuse_settled");
    EXPECT_EQ(full.details.at("settled_reuses"), 0);
    EXPECT_GT(reused.details.at("settled_reuses").get<int>(), 0);
    EXPECT_NEAR(reused.metrics.energy, full.metrics.energy,
                1e-10 * full.metrics.energy);
    EXPECT_LE(reused.metrics.max_penetration, 1e-9);
    EXPECT_LT(reused.iterations, full.iterations);
  }
}

// A runner-up finalist stopped on its way into the first finalist's basin
// was in that basin: run to convergence, it ends where the first did (the
// multi-start's same-basin test, kSameBasin = 1e-6), and stopping it changes
// nothing but the iterations.
TEST(CeresMergeFinalists, TheStoppedRunnerUpEndsInTheFirstsBasin) {
  int merges = 0;
  // (The root part at its own N skips the multi-start: its way round is
  // settled at the projected start. At N = 1000 it screens.)
  for (const char* file :
       {"problems/extra/root-N1000.json", "problems/tip.json"}) {
    SCOPED_TRACE(file);
    const auto [merged, full] =
        SolveWithAndWithout(file, "ceres.merge_finalists");
    const nlohmann::json& m = merged.details.at("multistart");
    const nlohmann::json& f = full.details.at("multistart");
    EXPECT_TRUE(f.at("merged_finalists").empty());
    const int chosen = m.at("chosen").get<int>();
    const double first =
        f.at("finalist_energies").at(std::to_string(chosen)).get<double>();
    for (const nlohmann::json& k : m.at("merged_finalists")) {
      const double runner_up = f.at("finalist_energies")
                                   .at(std::to_string(k.get<int>()))
                                   .get<double>();
      EXPECT_NEAR(runner_up, first, 1e-6 * first);
      ++merges;
    }
    EXPECT_EQ(merged.metrics.energy, full.metrics.energy);
    EXPECT_LE(merged.metrics.max_penetration, 1e-9);
    EXPECT_LE(merged.iterations, full.iterations);
  }
  EXPECT_GT(merges, 0);
}

// Cross-check seed 1, cone18: start and goal almost opposite on a thin
// elliptic cone. The multistart's coarse screening picks the winding the
// other way round, 2.6e-4 higher; the projected start's re-solve reaches
// Ipopt's (which starts from the projected chord).
TEST(CeresProjectedChallenger, ReachesTheChordsWindingAfterAMultistart) {
  const Problem problem = ParseProblem(nlohmann::json::parse(R"({
    "name": "cone-winding",
    "solid": {"type": "elliptic_cone", "semi_axis_a": 0.4808945832858471,
              "semi_axis_b": 0.11336453724618721,
              "apex_z": 6.9206089231406445, "z_min": 0.0, "z_max": 3.5},
    "start": [0.3753770447824349, -0.040521443085914696, 0.9790644480897627],
    "goal": [-0.20006928048653141, 0.034541836978943266, 3.3517889249914],
    "waypoints": 18, "feasibility": "on_surface"})"));
  const SolveResult ceres = testing::SolveWith(
      "ceres", problem,
      {{"search.strategy", "search"}, {"search.proof", "false"}});
  const SolveResult ipopt = testing::SolveWith("ipopt", problem);
  ASSERT_EQ(ceres.status, SolveStatus::kConverged);
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged);
  const double multistart =
      ceres.details.at("multistart").at("refined_energies").at(0).get<double>();
  EXPECT_GT(multistart, (1 + 1e-4) * ipopt.metrics.energy);
  EXPECT_TRUE(ceres.details.at("projected_start").at("won").get<bool>());
  EXPECT_NEAR(ceres.metrics.energy, ipopt.metrics.energy,
              1e-8 * ipopt.metrics.energy);
  EXPECT_LE(ceres.metrics.max_surface_gap, 1e-9);
  // The proof search (on by default) reaches the same winding.
  const SolveResult proof = testing::SolveWith("ceres", problem);
  EXPECT_NEAR(proof.metrics.energy, ipopt.metrics.energy,
              1e-8 * ipopt.metrics.energy);
  EXPECT_LE(proof.metrics.max_surface_gap, 1e-9);
}

// problems/bench/cambered-s7-18-N30.json (issue 15's hard case): the
// face-boundary shifts accept two moves, and the full continuation from
// their assignment crawls to its per-run cap. Polished, it settles, the
// searches run and it reaches Ipopt's optimum (it stopped 0.27 % above).
TEST(CeresPolish, SettlesAContinuationThatCrawlsAfterTheShifts) {
  const Problem problem = LoadProblem(
      testing::SourcePath("problems/bench/cambered-s7-18-N30.json"));
  // The shifts and the polish are the search strategy's (auto runs the
  // branch and bound on a cambered segment).
  const SolveResult ceres =
      testing::SolveWith("ceres", problem, {{"search.strategy", "search"}});
  const SolveResult ipopt = testing::SolveWith("ipopt", problem);
  ASSERT_EQ(ceres.status, SolveStatus::kConverged) << ceres.details.dump();
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged);
  EXPECT_GT(ceres.details.at("boundary_shifts").get<int>(), 0);
  EXPECT_LE(ceres.metrics.max_penetration, 1e-9);
  EXPECT_NEAR(ceres.metrics.energy, ipopt.metrics.energy,
              1e-8 * ipopt.metrics.energy);
}

}  // namespace
}  // namespace bladepath
