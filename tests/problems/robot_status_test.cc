// The status rule with a robot: a path that breaks the robot's limits is
// infeasible whatever the solver said, the broken limit named.
#include <gtest/gtest.h>

#include <string>

#include "problems/metrics.h"
#include "problems/result_io.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using testing::StubSolver;

// Radius 1, a quarter turn and 1 m up in 11 steps of about 0.169 m.
Problem RobotCylinder(const nlohmann::json& robot) {
  nlohmann::json j = testing::CylinderProblemJson(1.0, 0.5 * M_PI, 1.0, 12);
  j["robot"] = robot;
  return ParseProblem(j);
}

nlohmann::json Fits() {
  return {{"step_max", 0.2},
          {"foot_radius", 0.05},
          {"foot_tolerance", 0.002},
          {"clearance", 0.02}};
}

// The helix of even steps from start to goal on the side.
Path OnSide(const Problem& p) {
  const int n = p.num_waypoints;
  Path path(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    path.row(i) << std::cos(0.5 * M_PI * s), std::sin(0.5 * M_PI * s),
        p.start.z() + s * (p.goal.z() - p.start.z());
  }
  return path;
}

SolveResult StubRun(const Problem& p, const Path& path,
                    SolveStatus status = SolveStatus::kConverged) {
  return StubSolver(path, status).Solve(p, SolveRequest());
}

// Solver::Solve's string; a solver's own number of that name (Ipopt's)
// stays where nothing is violated.
std::string Violation(const SolveResult& r) {
  const auto it = r.details.find("constraint_violation");
  return it != r.details.end() && it->is_string() ? it->get<std::string>() : "";
}

TEST(RobotStatus, APathWithinTheLimitsConverges) {
  const Problem p = RobotCylinder(Fits());
  const SolveResult r = StubRun(p, OnSide(p));
  EXPECT_EQ(r.status, SolveStatus::kConverged) << Violation(r);
  ASSERT_TRUE(r.metrics.robot.has_value());
  EXPECT_EQ(r.metrics.robot->steps, 11);
  EXPECT_LE(r.metrics.robot->max_step, 0.2);
  EXPECT_GE(r.metrics.robot->min_foot_margin, 0.0);
}

TEST(RobotStatus, EachBrokenLimitIsNamed) {
  struct Case {
    const char* key;
    double value;
    const char* prefix;
  };
  const Case cases[] = {
      {"step_max", 0.15, "max_step "},
      {"step_min", 0.18, "min_step "},
      // Every footprint of the cylinder is forbidden, the start first.
      {"foot_tolerance", 0.001,
       "problem infeasible: the start is a forbidden footprint"},
      {"clearance", 0.001, "max_segment_depth "},
  };
  for (const Case& c : cases) {
    nlohmann::json robot = Fits();
    robot[c.key] = c.value;
    const Problem p = RobotCylinder(robot);
    for (SolveStatus flag : {SolveStatus::kConverged, SolveStatus::kAcceptable,
                             SolveStatus::kIterationLimit}) {
      const SolveResult r = StubRun(p, OnSide(p), flag);
      EXPECT_EQ(r.status, SolveStatus::kInfeasible) << c.key;
      EXPECT_EQ(r.details.at("solver_status"), StatusName(flag));
      EXPECT_EQ(Violation(r).rfind(c.prefix, 0), 0u) << Violation(r);
    }
  }
}

TEST(RobotStatus, TheFaceConstraintIsJudgedFirst) {
  nlohmann::json robot = Fits();
  robot["step_max"] = 0.01;
  const Problem p = RobotCylinder(robot);
  const SolveResult r = StubRun(p, StraightLinePath(p));
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_EQ(Violation(r).rfind("max_penetration ", 0), 0u) << Violation(r);
}

TEST(RobotStatus, NumericalErrorStays) {
  nlohmann::json robot = Fits();
  robot["step_max"] = 0.01;
  const Problem p = RobotCylinder(robot);
  const SolveResult r = StubRun(p, OnSide(p), SolveStatus::kNumericalError);
  EXPECT_EQ(r.status, SolveStatus::kNumericalError);
  EXPECT_EQ(Violation(r).rfind("max_step ", 0), 0u);
}

TEST(RobotStatus, StepToleranceIsRelative) {
  const Problem p = RobotCylinder(Fits());
  const Path path = OnSide(p);
  const double step = (path.row(1) - path.row(0)).norm();
  nlohmann::json robot = Fits();
  robot["step_max"] = step * (1.0 - 0.5 * kStepTolerance);
  EXPECT_EQ(StubRun(RobotCylinder(robot), path).status,
            SolveStatus::kConverged);
  robot["step_max"] = step * (1.0 - 2.0 * kStepTolerance);
  EXPECT_EQ(StubRun(RobotCylinder(robot), path).status,
            SolveStatus::kInfeasible);
}

TEST(RobotStatus, ResultJsonCarriesRobotMetricsOnlyWithARobot) {
  const Problem p = RobotCylinder(Fits());
  const nlohmann::json j = ResultToJson(p, "stub", StubRun(p, OnSide(p)));
  ASSERT_TRUE(j.contains("robot"));
  EXPECT_EQ(j["robot"]["limits"], Fits());
  EXPECT_EQ(j["robot"]["steps"], 11);
  for (const char* key :
       {"max_step", "min_step", "min_foot_margin", "max_segment_depth"}) {
    EXPECT_TRUE(j["robot"][key].is_number()) << key;
  }
  Problem seed = p;
  seed.robot.reset();
  EXPECT_FALSE(ResultToJson(seed, "stub", StubRun(seed, OnSide(seed)))
                   .contains("robot"));
}

TEST(RobotStatus, ARealSolverRunsAndTheStatusTellsTheTruth) {
  // Ipopt imposes reach and clearance; the status follows the metrics.
  const Problem p =
      LoadProblem(testing::SourcePath("problems/robot/root.json"));
  const SolveResult r = testing::SolveWith("ipopt", p);
  ASSERT_TRUE(r.metrics.robot.has_value());
  const std::string violation = RobotViolation(*p.robot, *r.metrics.robot);
  EXPECT_EQ(IsSuccess(r.status), violation.empty() && Violation(r).empty())
      << StatusName(r.status) << " " << Violation(r);
}

TEST(RobotStatus, TheMiddlePartsStepsAreHeldToStepMax) {
  // The seed's optimum takes the trailing edge in one 0.28 m step; with the
  // reach set no step exceeds 0.2 m. Ceres ends short of a plan: a footprint
  // next to the edge, its foot off the surface or overhanging it, breaks
  // min_foot_margin (docs/robot.md, Results), and the status says so.
  const Problem p =
      LoadProblem(testing::SourcePath("problems/robot/middle.json"));
  const SolveResult r = testing::SolveWith("ceres", p);
  EXPECT_LE(r.metrics.robot->max_step, 0.2 * (1.0 + kStepTolerance));
  const std::string violation = RobotViolation(*p.robot, *r.metrics.robot);
  EXPECT_EQ(IsSuccess(r.status), violation.empty() && Violation(r).empty())
      << StatusName(r.status) << " " << violation;
  if (!IsSuccess(r.status)) {
    EXPECT_EQ(violation.rfind("min_foot_margin", 0), 0u) << violation;
  }
}

}  // namespace
}  // namespace bladepath
