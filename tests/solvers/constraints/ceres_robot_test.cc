// Ceres's continuation with the robot's rows (solvers/ceres/continuation.cc):
// a first stage without them where its path keeps them (here), undone where
// it does not (the middle part:
// RobotStatus.TheMiddlePartsStepsAreHeldToStepMax). Judged by the shared
// metrics, against Ipopt on the same problem.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "problems/robot_metrics.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// Every robot limit kept by the shared metrics (RobotViolation, with their
// tolerances), not by the solver's flag.
void ExpectRobotKept(const Problem& p, const SolveResult& res,
                     const std::string& solver) {
  ASSERT_TRUE(res.metrics.robot.has_value()) << solver;
  EXPECT_EQ(RobotViolation(*p.robot, *res.metrics.robot), "") << solver;
}

// Both backends plan the problem within every limit and agree to 1e-8;
// returns Ceres's result.
SolveResult ExpectBothPlanAndAgree(const Problem& p) {
  const SolveResult ceres = testing::SolveWith("ceres", p);
  const SolveResult ipopt = testing::SolveWith("ipopt", p);
  EXPECT_EQ(ceres.status, SolveStatus::kConverged) << StatusName(ceres.status);
  EXPECT_EQ(ipopt.status, SolveStatus::kConverged) << StatusName(ipopt.status);
  ExpectRobotKept(p, ceres, "ceres");
  ExpectRobotKept(p, ipopt, "ipopt");
  EXPECT_LT(std::abs(testing::RelativeError(ceres.metrics.energy,
                                            ipopt.metrics.energy)),
            1e-8)
      << ceres.metrics.energy << " vs " << ipopt.metrics.energy;
  return ceres;
}

// Root to tip on the IEA-15 blade: the rows-off stage's path keeps the rows,
// and the two backends end at the same energy.
TEST(CeresRobot, Iea15RootToTipAgreesWithIpopt) {
  ExpectBothPlanAndAgree(LoadProblem(
      testing::SourcePath("problems/robot/iea15-root-to-tip.json")));
}

// The tip (problems/robot/tip.json, docs/robot.md "The tip problem"): its
// ends on admissible footprints, both backends plan it and agree.
TEST(CeresRobot, TipAgreesWithIpopt) {
  const SolveResult ceres = ExpectBothPlanAndAgree(
      LoadProblem(testing::SourcePath("problems/robot/tip.json")));
  ASSERT_TRUE(ceres.metrics.robot.has_value());
  EXPECT_GE(ceres.metrics.robot->start_foot_margin, 0.0);
  EXPECT_GE(ceres.metrics.robot->goal_foot_margin, 0.0);
}

}  // namespace
}  // namespace bladepath
