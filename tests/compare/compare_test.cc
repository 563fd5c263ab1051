// The comparison runner: reproducible tables, shards, resume.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "compare/suite.h"
#include "compare/tables.h"
#include "problems/types.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {
namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// runs.csv without its timing column (the last one).
std::string WithoutTiming(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

int Cli(const std::string& args) {
  const std::string cmd =
      std::string(BLADEPATH_CLI) + " " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WEXITSTATUS(status);
}

std::string Suite() { return testing::SourcePath("compare/suites/smoke.json"); }

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/compare_" + name + "." +
                          std::to_string(getpid());
  fs::remove_all(dir);
  return dir;
}

TEST(Compare, TwoRunsGiveIdenticalTablesApartFromTiming) {
  const std::string a = FreshDir("a"), b = FreshDir("b");
  ASSERT_EQ(Cli("compare " + Suite() + " --out " + a + " --jobs 2"), 0);
  ASSERT_EQ(Cli("compare " + Suite() + " --out " + b + " --jobs 1"), 0);
  const std::string csv = Slurp(a + "/runs.csv");
  EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 6);
  EXPECT_EQ(WithoutTiming(csv), WithoutTiming(Slurp(b + "/runs.csv")));
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "problem,solver,repeat,status,energy,length,max_penetration,"
            "max_surface_gap,lower_bound,gap,iterations,run_key,wall_time_ms");
  for (const char* f : {"summary.json", "report.md", "time_profile.csv"}) {
    EXPECT_TRUE(fs::exists(a + "/" + f)) << f;
  }
  const nlohmann::json summary =
      nlohmann::json::parse(Slurp(a + "/summary.json"));
  for (const char* key :
       {"git_revision", "compiler", "ipopt", "ceres", "eigen", "suitesparse",
        "cpu", "cores", "date", "seeds", "host"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
}

TEST(Compare, ShardsMergeToTheSameTable) {
  const std::string whole = FreshDir("whole"), s1 = FreshDir("s1"),
                    s2 = FreshDir("s2"), s3 = FreshDir("s3"),
                    merged = FreshDir("merged");
  ASSERT_EQ(Cli("compare " + Suite() + " --out " + whole), 0);
  ASSERT_EQ(Cli("compare " + Suite() + " --out " + s1 + " --shard 1/3"), 0);
  ASSERT_EQ(Cli("compare " + Suite() + " --out " + s2 + " --shard 2/3"), 0);
  // Merging before every shard is done is an input error naming the run.
  EXPECT_EQ(Cli("merge " + s1 + " " + s2 + " --out " + merged), 2);
  ASSERT_EQ(Cli("compare " + Suite() + " --out " + s3 + " --shard 3/3"), 0);
  ASSERT_EQ(Cli("merge " + s1 + " " + s2 + " " + s3 + " --out " + merged), 0);
  EXPECT_EQ(WithoutTiming(Slurp(merged + "/runs.csv")),
            WithoutTiming(Slurp(whole + "/runs.csv")));
}

TEST(Compare, ResumeSkipsFinishedRunsAndGivesTheSameTable) {
  const std::string dir = FreshDir("resume");
  ASSERT_EQ(Cli("compare " + Suite() + " --out " + dir), 0);
  const std::string first = Slurp(dir + "/runs.csv");
  // Lose some runs, as if the runner had been killed part way.
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir + "/runs"))
    files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::map<fs::path, fs::file_time_type> kept;
  for (size_t i = 0; i < files.size(); ++i) {
    if (i % 2 == 0) {
      fs::remove(files[i]);
    } else {
      kept[files[i]] = fs::last_write_time(files[i]);
    }
  }
  ASSERT_EQ(Cli("compare " + Suite() + " --out " + dir + " --resume"), 0);
  EXPECT_EQ(WithoutTiming(Slurp(dir + "/runs.csv")), WithoutTiming(first));
  for (const auto& [path, time] : kept) {
    EXPECT_EQ(fs::last_write_time(path), time) << path << " was rerun";
  }
  for (const fs::path& f : files) EXPECT_TRUE(fs::exists(f)) << f;
}

// The robot's auto-N problems: the report gives the N found and whether it
// is proven minimal (docs/robot.md: root needs 16 segments, tip 14, both
// proven), and no closed form at the first N tried stands in for the best
// known energy.
TEST(Compare, AutoWaypointRunsReportTheFewestFootsteps) {
  const std::string dir = FreshDir("auto");
  ASSERT_EQ(
      Cli("compare " + testing::SourcePath("compare/suites/robot-auto.json") +
          " --out " + dir),
      0);
  const std::string report = Slurp(dir + "/report.md");
  for (const char* solver : {"ipopt", "ceres"}) {
    EXPECT_NE(report.find(std::string("- ") + solver +
                          ": fewest footsteps N = 17 (16 segments), "
                          "minimality proven: 13 segments reach"),
              std::string::npos)
        << solver << "\n"
        << report;
    EXPECT_NE(report.find(std::string("- ") + solver +
                          ": fewest footsteps N = 15 (14 segments), "
                          "minimality proven: 13 segments reach"),
              std::string::npos)
        << solver;
  }
  EXPECT_EQ(report.find("(closed form)"), std::string::npos) << report;
  // Each run's robot metrics against its limits, read from its result.
  for (const char* solver : {"ipopt", "ceres"}) {
    for (const char* steps : {"16", "14"}) {
      EXPECT_NE(report.find(std::string("- ") + solver + ": robot: " + steps +
                            " steps, max_step 0.1"),
                std::string::npos)
          << solver << " " << steps << "\n"
          << report;
    }
  }
  EXPECT_NE(report.find("m (step_max 0.2 m), min_foot_margin 0.000"),
            std::string::npos);
  EXPECT_NE(report.find("m (clearance 0.02 m)\n"), std::string::npos);
  EXPECT_EQ(report.find("; breaks "), std::string::npos) << report;
}

TEST(Compare, BadSuitesAreInputErrors) {
  const std::string dir = FreshDir("bad");
  fs::create_directories(dir);
  const std::string root = testing::SourcePath("problems/root.json");
  const std::vector<std::string> suites = {
      R"({"name":"x","problems":["missing.json"],"solvers":[{"solver":"straight"}],"repeats":1})",
      R"({"name":"x","problems":[")" + root +
          R"("],"solvers":[{"solver":"nope"}],"repeats":1})",
      R"({"name":"x","problems":[")" + root +
          R"("],"solvers":[{"solver":"straight","set":{"bogus":"1"}}],"repeats":1})",
      R"({"name":"x","problems":[")" + root +
          R"("],"solvers":[{"solver":"straight"}],"repeats":0})",
      R"({"name":"x","problems":[")" + root +
          R"("],"solvers":[{"solver":"straight"}],"repeats":1,"extra":1})",
      R"({"name":"x","problems":[")" + root +
          R"("],"solvers":[{"solver":"straight"},{"solver":"straight"}],"repeats":1})",
      R"({"name":"x", "problems": [)",
  };
  for (size_t i = 0; i < suites.size(); ++i) {
    const std::string path = dir + "/suite" + std::to_string(i) + ".json";
    std::ofstream(path) << suites[i];
    const std::string out = dir + "/out" + std::to_string(i);
    EXPECT_EQ(Cli("compare " + path + " --out " + out), 2) << suites[i];
    EXPECT_FALSE(fs::exists(out)) << "partial output for " << suites[i];
  }
  EXPECT_EQ(Cli("compare " + Suite() + " --out " + dir + "/o --shard 4/3"), 2);
}

}  // namespace
}  // namespace bladepath
