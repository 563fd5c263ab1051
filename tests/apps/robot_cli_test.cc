// The command line with a robot: `bladepath plan` (a result's footprints as
// a footstep plan CSV), faults of the robot block, and "waypoints": "auto".
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <vector>

#include "tests/test_util.h"

namespace bladepath {
namespace {

struct CliRun {
  int code;
  std::string err;
};

std::string Temp(const std::string& name) {
  return ::testing::TempDir() + "/robot_plan." + std::to_string(getpid()) +
         "." + name;
}

CliRun RunCli(const std::string& args) {
  static int calls = 0;
  const std::string err_file = Temp("err" + std::to_string(calls++));
  const std::string cmd =
      std::string(BLADEPATH_CLI) + " " + args + " >/dev/null 2>" + err_file;
  const int status = std::system(cmd.c_str());
  CliRun run{WIFEXITED(status) ? WEXITSTATUS(status) : -1, ""};
  std::ifstream in(err_file);
  run.err.assign(std::istreambuf_iterator<char>(in), {});
  return run;
}

std::string Write(const std::string& name, const nlohmann::json& j) {
  const std::string path = Temp(name);
  std::ofstream(path) << j.dump(2);
  return path;
}

constexpr double kR = 1.0, kFoot = 0.05, kTol = 0.002;

// A robot problem on a cylinder of radius 1 with 5 footprints.
nlohmann::json ProblemJson() {
  nlohmann::json j = testing::CylinderProblemJson(kR, 0.4, 0.4, 5);
  j["name"] = "plan-test";
  j["robot"] = {
      {"step_max", 0.2}, {"foot_radius", kFoot}, {"foot_tolerance", kTol}};
  return j;
}

// A hand-made result: a helix of 4 even steps on the side.
nlohmann::json ResultJson(const std::string& problem_file) {
  nlohmann::json points = nlohmann::json::array();
  for (int i = 0; i < 5; ++i) {
    const double s = i / 4.0;
    points.push_back({std::cos(0.4 * s), std::sin(0.4 * s), 0.5 + 0.4 * s});
  }
  nlohmann::json j = {{"problem", "plan-test"}, {"waypoints", points}};
  if (!problem_file.empty()) j["robot"] = {{"problem_file", problem_file}};
  return j;
}

std::vector<std::vector<std::string>> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

TEST(RobotCli, PlanWritesOneRowPerFootprintWithAlternatingFeet) {
  const std::string problem = Write("problem.json", ProblemJson());
  const std::string result = Write("result.json", ResultJson(problem));
  const std::string csv = Temp("plan.csv");
  const CliRun r = RunCli("plan " + result + " --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto rows = ReadCsv(csv);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{
                         "step", "foot", "x", "y", "z", "normal_x", "normal_y",
                         "normal_z", "step_length", "foot_margin"}));
  const double step = std::hypot(2 * kR * std::sin(0.05), 0.1);
  const double margin = kTol - (kR - std::sqrt(kR * kR - kFoot * kFoot));
  for (int i = 0; i < 5; ++i) {
    const auto& row = rows[i + 1];
    ASSERT_EQ(row.size(), 10u);
    EXPECT_EQ(row[0], std::to_string(i));
    EXPECT_EQ(row[1], i % 2 == 0 ? "A" : "B");
    const double theta = 0.4 * i / 4.0;
    EXPECT_NEAR(std::stod(row[2]), std::cos(theta), 1e-15);
    EXPECT_NEAR(std::stod(row[5]), std::cos(theta), 1e-14);  // radial
    EXPECT_NEAR(std::stod(row[6]), std::sin(theta), 1e-14);
    EXPECT_NEAR(std::stod(row[7]), 0.0, 1e-14);
    EXPECT_NEAR(std::stod(row[8]), i == 0 ? 0.0 : step, 1e-15);
    EXPECT_NEAR(std::stod(row[9]), margin, 1e-12);
  }
  // --problem gives the same plan when the result names no problem file.
  const std::string bare = Write("bare.json", ResultJson(""));
  const std::string csv2 = Temp("plan2.csv");
  ASSERT_EQ(
      RunCli("plan " + bare + " --csv " + csv2 + " --problem " + problem).code,
      0);
  EXPECT_EQ(ReadCsv(csv2), rows);
}

TEST(RobotCli, PlanFaultsExitTwoNamingTheFieldOrFile) {
  const std::string problem = Write("p.json", ProblemJson());
  const std::string csv = Temp("out.csv");
  struct Case {
    std::string args, needle;
  };
  nlohmann::json seed = ProblemJson();
  seed.erase("robot");
  const std::string seed_file = Write("seed.json", seed);
  nlohmann::json short_result = ResultJson(problem);
  short_result["waypoints"].erase(1);
  nlohmann::json other = ResultJson(problem);
  other["problem"] = "other";
  const std::vector<Case> cases = {
      {"plan " + Write("bare.json", ResultJson("")) + " --csv " + csv,
       "robot.problem_file"},
      {"plan " + Write("r.json", ResultJson(problem)) + " --csv " + csv +
           " --problem " + seed_file,
       ": robot: missing"},
      {"plan " + Write("short.json", short_result) + " --csv " + csv,
       "waypoints"},
      {"plan " + Write("other.json", other) + " --csv " + csv, ": problem"},
      {"plan " + Temp("absent.json") + " --csv " + csv, "cannot open"},
      {"plan " + Write("r2.json", ResultJson(problem)) +
           " --csv /nonexistent-dir/plan.csv",
       "--csv"},
      {"plan " + Write("r3.json", ResultJson(problem)), "--csv"},
  };
  for (const Case& c : cases) {
    const CliRun r = RunCli(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
  }
}

TEST(RobotCli, BadRobotFieldsExitTwoNamingThem) {
  for (const char* key : {"step_max", "foot_radius", "foot_tolerance"}) {
    nlohmann::json j = ProblemJson();
    j["robot"][key] = -1.0;
    const CliRun r = RunCli("solve " + Write(std::string(key) + ".json", j) +
                            " --solver straight");
    EXPECT_EQ(r.code, 2) << key;
    EXPECT_NE(r.err.find(std::string("robot.") + key), std::string::npos)
        << r.err;
  }
  nlohmann::json j = ProblemJson();
  j["waypoints"] = "auto";
  j.erase("robot");
  const CliRun r = RunCli("solve " + Write("auto.json", j) + " --solver ceres");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("waypoints: \"auto\" needs a robot block"),
            std::string::npos)
      << r.err;
}

// Round a tall unit cylinder by 0.9 pi at one height, step_max 0.5 m. The
// shortest footprints lie evenly on the circle, n chords of 2 sin(0.45 pi /
// n): the fewest with a chord <= 0.5 m is n = 6 (0.467 m; n = 5 needs
// 0.556 m). Fewer are ruled out by the bound: the optimum at n segments,
// n (2 sin(0.45 pi / n))^2, exceeds n step_max^2 for n = 4 and 5
// (1.91 > 1, 1.55 > 1.25), and 3 segments reach 1.5 m < |goal - start|
// = 2 sin(0.45 pi) = 1.975 m.
TEST(RobotCli, AutoWaypointsFindsTheFewestStepsAndProvesIt) {
  nlohmann::json j = testing::CylinderProblemJson(kR, 0.9 * M_PI, 0.0, 3);
  j["name"] = "auto-test";
  // Tall, so that no path under the end caps is shorter than round the side.
  j["solid"]["z_min"] = -5.0;
  j["solid"]["z_max"] = 6.0;
  j["waypoints"] = "auto";
  j["robot"] = {
      {"step_max", 0.5}, {"foot_radius", kFoot}, {"foot_tolerance", kTol}};
  const std::string problem = Write("auto-ok.json", j);
  for (const char* solver : {"ipopt", "ceres"}) {
    const std::string result = Temp(std::string("auto-") + solver + ".json");
    const CliRun r =
        RunCli("solve " + problem + " --solver " + solver + " --out " + result);
    ASSERT_EQ(r.code, 0) << solver << " " << r.err;
    std::ifstream in(result);
    const nlohmann::json out = nlohmann::json::parse(in);
    EXPECT_EQ(out["waypoints"].size(), 7u) << solver;
    EXPECT_EQ(out["waypoints_minimal"], "proven")
        << solver << " " << out["waypoints_minimal_reason"];
    const nlohmann::json& a = out["details"]["waypoints_auto"];
    EXPECT_EQ(a["segments"], 6);
    ASSERT_EQ(a["tried"].size(), 3u) << a.dump();  // 4, 5, then 6
    EXPECT_EQ(a["tried"][0]["segments"], 4);
    const double chord = 2.0 * std::sin(0.45 * M_PI / 6.0);
    EXPECT_NEAR(out["energy"].get<double>(), 6.0 * chord * chord, 1e-8)
        << solver;
    EXPECT_LE(out["robot"]["max_step"].get<double>(), 0.5 * (1 + 1e-9));
    // The plan reads the N that was found.
    const std::string csv = Temp(std::string("auto-") + solver + ".csv");
    EXPECT_EQ(RunCli("plan " + result + " --csv " + csv).code, 0);
    EXPECT_EQ(ReadCsv(csv).size(), 8u);
  }
}

// Straight up a generator, 1 m with step_max 0.3 m: 4 steps of 0.25 m,
// minimal by distance alone (3 x 0.3 m < 1 m), energy 4 (0.25)^2.
TEST(RobotCli, AutoWaypointsUpAGeneratorIsMinimalByDistance) {
  nlohmann::json j = testing::CylinderProblemJson(kR, 0.0, 1.0, 3);
  j["name"] = "auto-line";
  j["waypoints"] = "auto";
  j["robot"] = {
      {"step_max", 0.3}, {"foot_radius", kFoot}, {"foot_tolerance", kTol}};
  const std::string result = Temp("auto-line.json");
  const CliRun r = RunCli("solve " + Write("auto-line-p.json", j) +
                          " --solver ipopt --out " + result);
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream in(result);
  const nlohmann::json out = nlohmann::json::parse(in);
  EXPECT_EQ(out["waypoints"].size(), 5u);
  EXPECT_EQ(out["waypoints_minimal"], "proven");
  EXPECT_NE(out["waypoints_minimal_reason"].get<std::string>().find(
                "3 segments reach at most"),
            std::string::npos)
      << out["waypoints_minimal_reason"];
  EXPECT_NEAR(out["energy"].get<double>(), 0.25, 1e-10);
}

// A cylinder of radius 0.5 m is too sharp for the foot everywhere (the
// sagitta 2.5 mm > 2 mm): the search stops at the first count, not proven.
TEST(RobotCli, AutoWaypointsStopsAtAForbiddenStart) {
  nlohmann::json j = testing::CylinderProblemJson(0.5, 0.5, 0.3, 3);
  j["name"] = "auto-sharp";
  j["waypoints"] = "auto";
  j["robot"] = {
      {"step_max", 0.2}, {"foot_radius", kFoot}, {"foot_tolerance", kTol}};
  const std::string result = Temp("auto-sharp.json");
  const CliRun r = RunCli("solve " + Write("auto-sharp-p.json", j) +
                          " --solver ipopt --out " + result);
  EXPECT_EQ(r.code, 3) << r.err;
  std::ifstream in(result);
  const nlohmann::json out = nlohmann::json::parse(in);
  EXPECT_EQ(out["status"], "infeasible");
  EXPECT_EQ(out["waypoints_minimal"], "not proven");
  EXPECT_EQ(out["waypoints_minimal_reason"].get<std::string>().rfind(
                "no plan: problem infeasible: the start is a forbidden", 0),
            0u)
      << out["waypoints_minimal_reason"];
  EXPECT_EQ(out["details"]["waypoints_auto"]["tried"].size(), 1u);
}

TEST(RobotCli, SolveWritesTheProblemFileThePlanReads) {
  const std::string problem = Write("solve.json", ProblemJson());
  const std::string result = Temp("solved.json");
  const CliRun r =
      RunCli("solve " + problem + " --solver ceres --out " + result);
  ASSERT_TRUE(r.code == 0 || r.code == 3) << r.err;
  std::ifstream in(result);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["robot"]["problem_file"], problem);
  EXPECT_EQ(RunCli("plan " + result + " --csv " + Temp("solved.csv")).code, 0);
  EXPECT_EQ(ReadCsv(Temp("solved.csv")).size(), 6u);
}

// Everything but timing, for comparing two runs' results.
nlohmann::json WithoutTiming(const nlohmann::json& j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : j.items()) {
      if (key.find("time") == std::string::npos)
        out[key] = WithoutTiming(value);
    }
    return out;
  }
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const nlohmann::json& v : j) out.push_back(WithoutTiming(v));
    return out;
  }
  return j;
}

// The robot's rows on a lofted blade are screened (both backends) and, with
// Ceres, evaluated ahead of each evaluation on worker threads
// (solvers/ceres/row_prepass.h): one thread and three give the same result.
TEST(RobotCli, ALoftSolveIsTheSameOnOneThreadAndOnThree) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(
      testing::SourcePath("problems/robot/iea15-root-to-tip.json")));
  j["solid"]["file"] =
      testing::SourcePath("problems/blades/windio/IEA-15-240-RWT.windIO2.yaml");
  j["solid"]["span"] = {0.3, 0.4};
  j["start"]["s"] = 0.31;
  j["goal"]["s"] = 0.37;
  j["waypoints"] = 40;
  const std::string problem = Write("loft-threads.json", j);
  for (const std::string solver : {"ceres", "ipopt"}) {
    nlohmann::json results[2];
    for (int k = 0; k < 2; ++k) {
      const std::string out =
          Temp("loft-threads-" + solver + std::to_string(k));
      const std::string cmd =
          "BLADEPATH_THREADS=" + std::string(k ? "3" : "1") + " " +
          BLADEPATH_CLI + " solve " + problem + " --solver " + solver +
          " --out " + out + " >/dev/null 2>&1";
      const int status = std::system(cmd.c_str());
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
      results[k] = WithoutTiming(nlohmann::json::parse(std::ifstream(out)));
    }
    EXPECT_EQ(results[0]["status"], "converged") << solver;
    EXPECT_EQ(results[0], results[1]) << solver;
  }
}

}  // namespace
}  // namespace bladepath
