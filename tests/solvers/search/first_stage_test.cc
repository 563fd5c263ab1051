// search.first_stage: each first stage under each backend that runs
// search::Solve reaches the cylinder's closed-form optimum on its own (the
// searches off), the default stays the backend's own, and a bad value is an
// InputError naming the key.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/registry.h"
#include "solvers/search/options.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// Searches and proof off: what comes back is the first stage's own result.
std::map<std::string, std::string> StageAlone(const std::string& stage) {
  return {{"search.first_stage", stage},
          {"search.strategy", "search"},
          {"search.proof", "false"},
          {"search.cut_search", "false"},
          {"search.discrete_start", "false"}};
}

TEST(FirstStage, EveryStageReachesTheCylindersOptimum) {
  const Problem problem = ParseProblem(
      testing::CylinderProblemJson(0.95, 0.8 * M_PI, 1.0, 40, "outside"));
  double optimum = 0.0;
  ASSERT_TRUE(ClosedFormOptimalEnergy(problem, &optimum));
  for (const std::string solver : {"ipopt", "ceres"}) {
    for (const std::string stage : {"levels", "multistart", "projected"}) {
      SCOPED_TRACE(solver + " " + stage);
      const SolveResult r =
          testing::SolveWith(solver, problem, StageAlone(stage));
      ASSERT_EQ(r.status, SolveStatus::kConverged) << r.details.dump();
      EXPECT_NEAR(r.metrics.energy, optimum, 1e-8 * optimum);
      EXPECT_LE(r.metrics.max_penetration, kFeasibilityTolerance);
      const std::string init = r.details.at("init").get<std::string>();
      if (stage == "multistart") {
        // The multistart stops at the projected start where that already
        // settles which way round; otherwise it logs its screening.
        EXPECT_TRUE(init == "projected" ||
                    (init == "multistart" &&
                     r.details.at("multistart").at("candidates") > 2))
            << init;
      } else {
        EXPECT_EQ(init, stage);
      }
    }
  }
}

TEST(FirstStage, DefaultIsTheBackendsOwn) {
  const Problem problem = ParseProblem(
      testing::CylinderProblemJson(0.95, 0.8 * M_PI, 1.0, 40, "outside"));
  const SolveResult ipopt = testing::SolveWith("ipopt", problem);
  EXPECT_EQ(ipopt.details.at("init"), "levels");
  // Coarse to fine: more than one waypoint count solved.
  EXPECT_GT(ipopt.details.at("levels").size(), 1u);
  const SolveResult ceres = testing::SolveWith("ceres", problem);
  const std::string init = ceres.details.at("init").get<std::string>();
  EXPECT_TRUE(init == "multistart" || init == "projected") << init;
}

TEST(FirstStage, BadValueNamesTheKey) {
  const Problem problem = ParseProblem(
      testing::CylinderProblemJson(0.95, 0.8 * M_PI, 1.0, 12, "outside"));
  for (const std::string solver : {"ipopt", "ceres"}) {
    try {
      BuildRequest(problem, *MakeSolver(solver),
                   {{"search.first_stage", "coarse"}});
      ADD_FAILURE() << solver << " accepted search.first_stage=coarse";
    } catch (const InputError& e) {
      // A shared option is named as the user spells it.
      EXPECT_EQ(e.field(), "search.first_stage") << e.what();
    }
  }
  // Options built through the API, past BuildRequest's check.
  try {
    search::ReadFirstStage({{"search.first_stage", "coarse"}},
                           search::FirstStage::kLevels);
    ADD_FAILURE() << "ReadFirstStage accepted coarse";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "search.first_stage") << e.what();
    EXPECT_NE(std::string(e.what()).find("coarse"), std::string::npos);
  }
  EXPECT_EQ(search::ReadFirstStage({{"search.first_stage", "auto"}},
                                   search::FirstStage::kMultistart),
            search::FirstStage::kMultistart);
}

}  // namespace
}  // namespace bladepath
