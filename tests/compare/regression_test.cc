// Regression of optimum quality: a fast subset of the result suite is rerun
// and compared with the committed baseline (tests/regression/baseline.csv,
// written by scripts/update_baseline.sh), and with closed forms.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "compare/tables.h"
#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {
namespace fs = std::filesystem;

// Stated tolerances.
constexpr double kEnergyRelTol = 1e-9;  // energy may not rise by more than this
constexpr double kPenetrationSlack = 1e-9;  // m, allowed above the baseline's
constexpr double kClosedFormRelTol = 1e-8;  // exact backends vs the closed form

struct Row {
  std::string status;
  double energy, penetration, lower_bound;
};

// Rows keyed problem/solver/repeat; columns found by the header's names.
std::map<std::string, Row> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, Row> rows;
  std::string line;
  std::getline(in, line);
  std::map<std::string, size_t> col;
  {
    std::stringstream hs(line);
    size_t k = 0;
    for (std::string cell; std::getline(hs, cell, ',');) col[cell] = k++;
  }
  for (const char* name : {"problem", "solver", "repeat", "status", "energy",
                           "max_penetration", "lower_bound"}) {
    if (!col.count(name)) ADD_FAILURE() << path << ": no column " << name;
  }
  if (col.size() < 7) return rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    if (f.size() != col.size()) continue;
    rows[f[col["problem"]] + "/" + f[col["solver"]] + "/" + f[col["repeat"]]] =
        {f[col["status"]], std::stod(f[col["energy"]]),
         std::stod(f[col["max_penetration"]]),
         std::stod(f[col["lower_bound"]])};
  }
  return rows;
}

class Regression : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per process: ctest runs each test case in its own.
    out_ = ::testing::TempDir() + "/regression." + std::to_string(getpid());
    fs::remove_all(out_);
    const std::string cmd = std::string(BLADEPATH_CLI) + " compare " +
                            testing::SourcePath("tests/regression/suite.json") +
                            " --out " + out_ + " --jobs 2 >/dev/null 2>&1";
    ran_ = std::system(cmd.c_str()) == 0;
  }
  void SetUp() override {
    ASSERT_TRUE(ran_) << "bladepath compare of the suite failed";
  }
  static std::string out_;
  static bool ran_;
};
std::string Regression::out_;
bool Regression::ran_ = false;

TEST_F(Regression, NoSolverIsWorseThanItsBaseline) {
  const auto baseline =
      ReadCsv(testing::SourcePath("tests/regression/baseline.csv"));
  const auto now = ReadCsv(out_ + "/runs.csv");
  ASSERT_FALSE(baseline.empty());
  EXPECT_EQ(now.size(), baseline.size()) << "the suite and the baseline differ";
  for (const auto& [key, base] : baseline) {
    ASSERT_TRUE(now.count(key)) << key << " missing from the rerun";
    const Row& row = now.at(key);
    EXPECT_EQ(row.status, base.status) << key;
    EXPECT_LE(row.energy, base.energy * (1 + kEnergyRelTol)) << key;
    EXPECT_LE(row.penetration, base.penetration + kPenetrationSlack) << key;
    // The proven bound may not weaken, and no proof may pass the best
    // feasible energy the baseline knows for that problem.
    EXPECT_GE(row.lower_bound, base.lower_bound * (1 - kEnergyRelTol)) << key;
  }
  std::map<std::string, double> best;  // per problem, feasible rows
  for (const auto& [key, base] : baseline) {
    if (base.penetration > kPenetrationSlack) continue;
    const std::string problem = key.substr(0, key.find('/'));
    if (!best.count(problem) || base.energy < best[problem]) {
      best[problem] = base.energy;
    }
  }
  for (const auto& [key, row] : now) {
    const std::string problem = key.substr(0, key.find('/'));
    if (best.count(problem)) {
      EXPECT_LE(row.lower_bound, best[problem] * (1 + kEnergyRelTol)) << key;
    }
  }
}

TEST_F(Regression, ExactBackendsMeetTheCylinderClosedForm) {
  std::ifstream in(out_ + "/runs.csv");
  std::string line;
  std::getline(in, line);
  int checked = 0;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<std::string> f;
    for (std::string cell; std::getline(ls, cell, ',');) f.push_back(cell);
    if (f[1] != "ipopt" && f[1] != "ceres") continue;
    std::string file;
    for (const char* dir : {"problems/", "problems/extra/"}) {
      if (fs::exists(testing::SourcePath(dir + f[0] + ".json"))) {
        file = testing::SourcePath(dir + f[0] + ".json");
      }
    }
    bool closed = false;
    const double best = compare::BestKnownEnergy(file, {}, &closed);
    if (!closed) continue;
    EXPECT_NEAR(std::stod(f[4]), best, kClosedFormRelTol * best) << line;
    EXPECT_LE(std::stod(f[6]), 1e-9) << line;
    // f[8], lower_bound: the result's own proof reaches the closed form.
    EXPECT_LE(std::stod(f[8]), best * (1 + 1e-12)) << line;
    EXPECT_NEAR(std::stod(f[8]), best, kClosedFormRelTol * best) << line;
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

}  // namespace
}  // namespace bladepath
