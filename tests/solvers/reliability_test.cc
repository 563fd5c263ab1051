// Reliability: limits are honoured, faults in the geometry become statuses
// (never escaping exceptions), outputs survive a killed run, and results do
// not depend on --jobs.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "problems/problem.h"
#include "problems/solid.h"
#include "solvers/registry.h"
#include "solvers/test/conformance.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {
namespace fs = std::filesystem;

const std::vector<std::string> kBackends = {"ipopt", "ceres", "nn_sa"};

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Cli(const std::string& args) {
  const std::string cmd =
      std::string(BLADEPATH_CLI) + " " + args + " >/dev/null 2>&1";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

Problem Part(const std::string& rel) {
  return LoadProblem(testing::SourcePath("problems/" + rel + ".json"));
}

class EveryBackend : public ::testing::TestWithParam<std::string> {};

// --set max_time_s is honoured within 10 % + 50 ms, with status time_limit.
TEST_P(EveryBackend, HonoursTimeLimit) {
  const Problem p = Part("extra/root-N10000");
  const std::unique_ptr<Solver> s = MakeSolver(GetParam());
  const double limit = 0.3;
  const SolveResult r =
      s->Solve(p, BuildRequest(p, *s, {{"max_time_s", std::to_string(limit)}}));
  EXPECT_LE(r.wall_time_ms, 1000 * (1.1 * limit + 0.05))
      << StatusName(r.status);
  if (!IsSuccess(r.status)) {
    EXPECT_EQ(testing::OwnStatus(r), SolveStatus::kTimeLimit);
  }
  EXPECT_EQ(r.waypoints.rows(), p.num_waypoints);
}

TEST_P(EveryBackend, HonoursIterationLimitWithExitThree) {
  const std::string out =
      ::testing::TempDir() + "/iter_" + GetParam() + ".json";
  fs::remove(out);
  const int code =
      Cli("solve " + testing::SourcePath("problems/middle.json") +
          " --solver " + GetParam() + " --set max_iterations=1 --out " + out);
  EXPECT_EQ(code, 3);
  const nlohmann::json j = nlohmann::json::parse(Slurp(out));
  // nn_sa's one loop leaves the path inside: infeasible, its own word kept.
  EXPECT_EQ(j["details"].value("solver_status", j["status"]),
            "iteration_limit");
  EXPECT_EQ(j["waypoints"].size(), 18u);
}

// A face that turns NaN in part of space: the solve must end with a status,
// not an exception or a crash.
class PoisonedFace final : public Face {
 public:
  explicit PoisonedFace(const Face& inner)
      : Face(inner.name()), inner_(inner) {}
  double Value(const Vec3& p) const override {
    return Poison(p, inner_.Value(p));
  }
  Vec3 Gradient(const Vec3& p) const override {
    return Vec3::Constant(Poison(p, 1.0)).cwiseProduct(inner_.Gradient(p));
  }
  Mat3 Hessian(const Vec3& p) const override { return inner_.Hessian(p); }
  bool NearestSurfacePoint(const Vec3& p, Vec3* q) const override {
    return inner_.NearestSurfacePoint(p, q);
  }
  std::vector<Vec3> SurfaceStationaryPoints(const Vec3& p) const override {
    return inner_.SurfaceStationaryPoints(p);
  }

 private:
  // NaN in the half space y > 0.3 (away from start and goal).
  static double Poison(const Vec3& p, double v) {
    return p.y() > 0.3 ? std::numeric_limits<double>::quiet_NaN() : v;
  }
  const Face& inner_;
};

TEST_P(EveryBackend, NonFiniteGeometryBecomesAStatus) {
  const Problem root = Part("root");
  std::vector<std::unique_ptr<Face>> faces;
  for (int m = 0; m < root.solid->num_faces(); ++m) {
    faces.push_back(std::make_unique<PoisonedFace>(root.solid->face(m)));
  }
  Problem p = root;
  p.solid = std::make_shared<Solid>("poisoned", std::move(faces),
                                    root.solid->bounding_box(),
                                    nlohmann::json::object());
  const std::unique_ptr<Solver> s = MakeSolver(GetParam());
  SolveResult r;
  ASSERT_NO_THROW(r = s->Solve(p, BuildRequest(p, *s, {{"max_time_s", "5"}})));
  EXPECT_EQ(r.waypoints.rows(), p.num_waypoints);
  // Whatever the solver made of it, the verdict comes from the metrics.
  if (IsSuccess(r.status)) {
    EXPECT_TRUE(r.waypoints.allFinite());
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, EveryBackend, ::testing::ValuesIn(kBackends),
                         [](const auto& info) { return info.param; });

std::string WriteSuite(const std::string& dir) {
  fs::create_directories(dir);
  const std::string path = dir + "/suite.json";
  std::ofstream(path) << R"({ "name": "kill",
    "problems": [")" << testing::SourcePath("problems/root.json")
                      << R"(", ")" << testing::SourcePath("problems/tip.json")
                      << R"(", ")"
                      << testing::SourcePath(
                             "problems/extra/cylinder-dtheta0.80pi.json")
                      << R"("],
    "solvers": [ {"solver": "ipopt"}, {"solver": "ceres"}, {"solver": "nn_sa"} ],
    "repeats": 2 })";
  return path;
}

std::string WithoutTiming(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// Kill a comparison part way, resume it: the same table as an uninterrupted
// run, and no truncated run file at any point.
TEST(Outputs, KilledCompareResumesToTheSameTable) {
  const std::string base = ::testing::TempDir() + "/kill";
  fs::remove_all(base);
  const std::string suite = WriteSuite(base);
  ASSERT_EQ(Cli("compare " + suite + " --out " + base + "/whole --jobs 2"), 0);
  const std::string whole = Slurp(base + "/whole/runs.csv");

  const std::string dir = base + "/killed";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(BLADEPATH_CLI, BLADEPATH_CLI, "compare", suite.c_str(), "--out",
          dir.c_str(), "--jobs", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until a few runs are done, then kill the runner and its children.
  for (int i = 0; i < 400; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (fs::exists(dir + "/runs") &&
        std::distance(fs::directory_iterator(dir + "/runs"),
                      fs::directory_iterator{}) >= 3) {
      break;
    }
  }
  kill(pid, SIGKILL);
  int status;
  waitpid(pid, &status, 0);
  EXPECT_FALSE(fs::exists(dir + "/runs.csv"))
      << "the run finished before it was killed";
  for (const auto& entry : fs::directory_iterator(dir + "/runs")) {
    if (entry.path().extension() != ".json") continue;
    nlohmann::json run;
    EXPECT_NO_THROW(run = nlohmann::json::parse(Slurp(entry.path().string())))
        << entry.path();
  }
  ASSERT_EQ(Cli("compare " + suite + " --out " + dir + " --resume --jobs 2"),
            0);
  EXPECT_EQ(WithoutTiming(Slurp(dir + "/runs.csv")), WithoutTiming(whole));
}

// The same input gives the same result JSON apart from timing, whatever --jobs.
TEST(Determinism, ResultsDoNotDependOnJobs) {
  const std::string base = ::testing::TempDir() + "/jobs";
  fs::remove_all(base);
  const std::string suite = WriteSuite(base);
  ASSERT_EQ(Cli("compare " + suite + " --out " + base + "/j1 --jobs 1"), 0);
  ASSERT_EQ(Cli("compare " + suite + " --out " + base + "/j2 --jobs 2"), 0);
  int compared = 0;
  for (const auto& entry : fs::directory_iterator(base + "/j1/runs")) {
    nlohmann::json a = nlohmann::json::parse(Slurp(entry.path().string()));
    nlohmann::json b = nlohmann::json::parse(
        Slurp(base + "/j2/runs/" + entry.path().filename().string()));
    for (nlohmann::json* j : {&a, &b}) {
      j->erase("wall_time_ms");
      (*j)["details"].erase("time_s");
      (*j)["details"].erase("wall_time_ms");
      (*j)["details"].erase("solve_time_s");
    }
    EXPECT_EQ(a["waypoints"], b["waypoints"]) << entry.path();
    EXPECT_EQ(a["energy"], b["energy"]);
    EXPECT_EQ(a["status"], b["status"]);
    ++compared;
  }
  EXPECT_EQ(compared, 18);
}

}  // namespace
}  // namespace bladepath
