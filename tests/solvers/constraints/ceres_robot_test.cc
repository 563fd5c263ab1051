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

// Middle with a 20 mm foot (problems/robot/middle-foot-20mm.json,
// docs/robot.md "Crossing an edge with a smaller foot"): the path crosses the
// trailing edge onto the pressure face with the chord over the corner at the
// clearance and a footprint at margin 0, so both rows are active.
TEST(CeresRobot, MiddleWithA20mmFootCrossesTheTrailingEdge) {
  const Problem p =
      LoadProblem(testing::SourcePath("problems/robot/middle-foot-20mm.json"));
  const SolveResult ceres = ExpectBothPlanAndAgree(p);
  ASSERT_TRUE(ceres.metrics.robot.has_value());
  EXPECT_NEAR(ceres.metrics.robot->max_segment_depth, *p.robot->clearance,
              1e-6);
  EXPECT_NEAR(ceres.metrics.robot->min_foot_margin, 0.0, 1e-6);
  // From the suction face (y > 0) to the pressure face (y < 0).
  EXPECT_GT(ceres.waypoints(0, 1), 0.0);
  EXPECT_LT(ceres.waypoints(ceres.waypoints.rows() - 1, 1), 0.0);
}

// Middle with a 30 mm foot: Ipopt's first solve ends infeasible with no
// footprint on the trailing edge (the chord over both corners too deep);
// the search phase's bridge move puts one there and the re-solve plans it.
// Ceres plans it too, its penalty ending above Ipopt's energy.
TEST(CeresRobot, BridgeMovePutsAFootOnMiddlesTrailingEdge) {
  Problem p =
      LoadProblem(testing::SourcePath("problems/robot/middle-foot-20mm.json"));
  p.robot->foot_radius = 0.03;
  const SolveResult ipopt = testing::SolveWith("ipopt", p);
  EXPECT_EQ(ipopt.status, SolveStatus::kConverged) << StatusName(ipopt.status);
  ExpectRobotKept(p, ipopt, "ipopt");
  ASSERT_TRUE(ipopt.details.contains("bridge_repair")) << ipopt.details;
  EXPECT_TRUE(ipopt.details["bridge_repair"]["settled"].get<bool>());
  EXPECT_GE(ipopt.details["waypoints_per_face"]["trailing_edge"].get<int>(), 1);
  const SolveResult ceres = testing::SolveWith("ceres", p);
  EXPECT_EQ(ceres.status, SolveStatus::kConverged) << StatusName(ceres.status);
  ExpectRobotKept(p, ceres, "ceres");
  EXPECT_GT(ceres.metrics.energy, ipopt.metrics.energy * (1.0 - 1e-10));
}

// Round the IEA-15 leading edge with a 30 mm foot: the 50 mm foot of
// iea15-round-leading-edge.json has no plan there, this one does, with the
// reach and a foot margin active.
TEST(CeresRobot, LeadingEdgeWithA30mmFootAgreesWithIpopt) {
  const Problem p = LoadProblem(testing::SourcePath(
      "problems/robot/iea15-round-leading-edge-foot-30mm.json"));
  const SolveResult ceres = ExpectBothPlanAndAgree(p);
  ASSERT_TRUE(ceres.metrics.robot.has_value());
  EXPECT_NEAR(ceres.metrics.robot->max_step, p.robot->step_max, 1e-6);
  EXPECT_NEAR(ceres.metrics.robot->min_foot_margin, 0.0, 1e-6);
}

// Across the IEA-15 trailing edge with a 20 mm foot at N = 56: Ipopt's
// clearance rows hold each chord's deepest point (clearance.h), and it plans
// the crossing, a footprint on the blunt edge. Ceres, whose rows keep fixed
// points, is judged by the same metrics: converged only if they find no
// limit broken.
TEST(CeresRobot, IpoptPlansTheTrailingEdgeWithA20mmFoot) {
  const Problem p = LoadProblem(testing::SourcePath(
      "problems/robot/iea15-round-trailing-edge-foot-20mm.json"));
  const SolveResult ipopt = testing::SolveWith("ipopt", p);
  EXPECT_EQ(ipopt.status, SolveStatus::kConverged) << StatusName(ipopt.status);
  ExpectRobotKept(p, ipopt, "ipopt");
  const SolveResult ceres = testing::SolveWith("ceres", p);
  ASSERT_TRUE(ceres.metrics.robot.has_value());
  EXPECT_TRUE(ceres.status != SolveStatus::kConverged ||
              RobotViolation(*p.robot, *ceres.metrics.robot).empty())
      << StatusName(ceres.status);
}

}  // namespace
}  // namespace bladepath
