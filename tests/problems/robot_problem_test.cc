// The `robot` block of problem files: every fault names its field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "problems/robot_metrics.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

nlohmann::json WithRobot(const nlohmann::json& robot) {
  nlohmann::json j = testing::CylinderProblemJson(1.0, 0.5 * M_PI, 1.0, 12);
  j["robot"] = robot;
  return j;
}

nlohmann::json DefaultRobot() {
  return {{"step_max", 0.2},
          {"foot_radius", 0.05},
          {"foot_tolerance", 0.002},
          {"clearance", 0.02}};
}

std::string FaultField(const nlohmann::json& j) {
  try {
    ParseProblem(j);
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

TEST(RobotProblem, ParsesAndRoundTrips) {
  nlohmann::json robot = DefaultRobot();
  robot["step_min"] = 0.05;
  const Problem p = ParseProblem(WithRobot(robot));
  ASSERT_TRUE(p.robot.has_value());
  EXPECT_EQ(p.robot->step_max, 0.2);
  EXPECT_EQ(*p.robot->step_min, 0.05);
  EXPECT_EQ(p.robot->foot_radius, 0.05);
  EXPECT_EQ(p.robot->foot_tolerance, 0.002);
  EXPECT_EQ(*p.robot->clearance, 0.02);
  EXPECT_EQ(ProblemToJson(p)["robot"], robot);
}

TEST(RobotProblem, OptionalFieldsMayBeAbsent) {
  nlohmann::json robot = DefaultRobot();
  robot.erase("clearance");
  const Problem p = ParseProblem(WithRobot(robot));
  EXPECT_FALSE(p.robot->step_min.has_value());
  EXPECT_FALSE(p.robot->clearance.has_value());
  EXPECT_FALSE(ProblemToJson(p)["robot"].contains("clearance"));
}

TEST(RobotProblem, NoBlockIsTheSeedsModel) {
  const Problem p =
      ParseProblem(testing::CylinderProblemJson(1.0, 0.5 * M_PI, 1.0, 12));
  EXPECT_FALSE(p.robot.has_value());
  EXPECT_FALSE(ProblemToJson(p).contains("robot"));
}

TEST(RobotProblem, FaultsNameTheField) {
  struct Case {
    const char* key;
    nlohmann::json value;  // null: erase the key
    const char* field;
  };
  const Case cases[] = {
      {"step_max", nullptr, "robot.step_max"},
      {"step_max", 0.0, "robot.step_max"},
      {"step_max", -0.1, "robot.step_max"},
      {"step_max", "0.2", "robot.step_max"},
      {"step_max", 5000.0, "robot.step_max"},
      {"step_min", -0.01, "robot.step_min"},
      {"step_min", 0.3, "robot.step_min"},  // above step_max
      {"foot_radius", nullptr, "robot.foot_radius"},
      {"foot_radius", 0.0, "robot.foot_radius"},
      {"foot_tolerance", nullptr, "robot.foot_tolerance"},
      {"foot_tolerance", -1e-3, "robot.foot_tolerance"},
      {"clearance", -0.01, "robot.clearance"},
      {"clearance", true, "robot.clearance"},
      {"stride", 0.2, "robot.stride"},  // unknown key
  };
  for (const Case& c : cases) {
    nlohmann::json robot = DefaultRobot();
    if (c.value.is_null()) {
      robot.erase(c.key);
    } else {
      robot[c.key] = c.value;
    }
    EXPECT_EQ(FaultField(WithRobot(robot)), c.field)
        << c.key << " = " << c.value.dump();
  }
  EXPECT_EQ(FaultField(WithRobot(0.2)), "robot");
}

TEST(RobotProblem, ZeroToleranceAndClearanceAreAllowed) {
  nlohmann::json robot = DefaultRobot();
  robot["foot_tolerance"] = 0.0;
  robot["clearance"] = 0.0;
  robot["step_min"] = 0.0;
  EXPECT_EQ(FaultField(WithRobot(robot)), "(no error)");
}

TEST(RobotProblem, AutoWaypointsNeedARobotAndStartAtTheFewestByDistance) {
  nlohmann::json j = WithRobot(DefaultRobot());
  j["waypoints"] = "auto";
  const Problem p = ParseProblem(j);
  EXPECT_TRUE(p.auto_waypoints);
  const double segments =
      std::ceil((p.goal - p.start).norm() / p.robot->step_max);
  EXPECT_EQ(p.num_waypoints, std::max(3, static_cast<int>(segments) + 1));
  j.erase("robot");
  try {
    ParseProblem(j);
    FAIL() << "auto parsed without a robot";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "waypoints");
    EXPECT_NE(std::string(e.what()).find("robot"), std::string::npos);
  }
  j["waypoints"] = "many";
  EXPECT_EQ(FaultField(j), "waypoints");
}

TEST(RobotProblem, ThePapersPartsCarryTheDefaultRobot) {
  for (const char* part : {"root", "middle", "tip"}) {
    const Problem p = LoadProblem(
        testing::SourcePath(std::string("problems/robot/") + part + ".json"));
    ASSERT_TRUE(p.robot.has_value()) << part;
    EXPECT_EQ(ProblemToJson(p)["robot"], DefaultRobot()) << part;
    const Problem seed = LoadProblem(
        testing::SourcePath(std::string("problems/") + part + ".json"));
    EXPECT_EQ(p.num_waypoints, seed.num_waypoints) << part;
    const double tol = p.robot->foot_tolerance, r = p.robot->foot_radius;
    if (std::string(part) != "tip") {
      EXPECT_EQ(p.start, seed.start) << part;
      EXPECT_EQ(p.goal, seed.goal) << part;
      continue;
    }
    // The seed's tip start and goal are forbidden footprints (margins
    // -0.0173 and -0.0011 m); the robot's lie on the flatter side.
    EXPECT_GT(FootDeviation(*seed.solid, seed.start, r), tol + 0.01);
    EXPECT_GT(FootDeviation(*seed.solid, seed.goal, r), tol);
    EXPECT_LT(FootDeviation(*p.solid, p.start, r), tol);
    EXPECT_LT(FootDeviation(*p.solid, p.goal, r), tol);
    // On the cone's side (face 0), not off it.
    EXPECT_NEAR(p.solid->face(0).Value(p.start), 0.0, 1e-12);
    EXPECT_NEAR(p.solid->face(0).Value(p.goal), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace bladepath
