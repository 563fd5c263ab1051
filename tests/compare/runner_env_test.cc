// The runner's children share the cores among its jobs (BLADEPATH_THREADS)
// unless the user has set it: a stand-in CLI writes the value it sees.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "compare/runner.h"
#include "compare/suite.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {
namespace fs = std::filesystem;

// `solve PROBLEM --solver S --out FILE`: FILE gets {"threads": VALUE}, ""
// where BLADEPATH_THREADS is unset.
std::string FakeCli(const std::string& dir) {
  const std::string path = dir + "/fake_bladepath.sh";
  std::ofstream(path) << "#!/bin/sh\n"
                         "printf '{\"threads\": \"%s\"}' "
                         "\"${BLADEPATH_THREADS-}\" > \"$6\"\n";
  fs::permissions(path, fs::perms::owner_all);
  return path;
}

std::vector<std::string> ThreadsSeen(int jobs) {
  const std::string dir = ::testing::TempDir() + "/runner_env." +
                          std::to_string(getpid()) + "." + std::to_string(jobs);
  fs::remove_all(dir);
  fs::create_directories(dir);
  compare::RunnerOptions options;
  options.out_dir = dir + "/out";
  options.bladepath_exe = FakeCli(dir);
  options.jobs = jobs;
  const compare::Suite suite =
      compare::LoadSuite(testing::SourcePath("compare/suites/smoke.json"));
  std::vector<std::string> seen;
  for (const compare::RunRecord& r : compare::ExecuteRuns(suite, options)) {
    seen.push_back(r.result.at("threads").get<std::string>());
  }
  fs::remove_all(dir);
  return seen;
}

TEST(RunnerEnvironment, JobsShareTheCoresUnlessTheUserSetsThreads) {
  ASSERT_EQ(unsetenv("BLADEPATH_THREADS"), 0);
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  const std::string shared = std::to_string(std::max(1, cores / 2));
  for (const std::string& t : ThreadsSeen(2)) EXPECT_EQ(t, shared);
  for (const std::string& t : ThreadsSeen(1)) EXPECT_EQ(t, "");
  ASSERT_EQ(setenv("BLADEPATH_THREADS", "3", 1), 0);
  const std::vector<std::string> user = ThreadsSeen(2);
  EXPECT_EQ(user.size(), 12u);
  for (const std::string& t : user) EXPECT_EQ(t, "3");
  unsetenv("BLADEPATH_THREADS");
}

}  // namespace
}  // namespace bladepath
