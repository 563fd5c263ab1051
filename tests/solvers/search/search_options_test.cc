// The shared search options: declared and read once for every backend.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "problems/problem.h"
#include "solvers/registry.h"
#include "solvers/search/global_strategy.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// The shared search options are spelled search.<key> for every backend, on
// the command line and in a problem file's "search" block; a per-backend
// spelling is an error that names the shared key.
// The InputError BuildRequest throws for `problem` and `set` on `solver`, as
// "field: message"; "" (and a failure) if it accepts them.
std::string Rejection(const Problem& problem, const std::string& solver,
                      const std::map<std::string, std::string>& set = {}) {
  try {
    BuildRequest(problem, *MakeSolver(solver), set);
  } catch (const InputError& e) {
    return e.what();  // "field: fault"
  }
  ADD_FAILURE() << solver << " accepted the options";
  return "";
}

TEST(SearchOptions, ReadOnceForEveryBackend) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/root.json"));
  for (const std::string name : {"ipopt", "ceres"}) {
    const std::unique_ptr<Solver> solver = MakeSolver(name);
    const SolveRequest r =
        BuildRequest(problem, *solver, {{"search.cut_search", "false"}});
    EXPECT_FALSE(r.options.at("search.cut_search").get<bool>()) << name;
    EXPECT_TRUE(r.options.at("search.proof").get<bool>()) << name;
    const std::string old =
        Rejection(problem, name, {{name + ".cut_search", "false"}});
    EXPECT_EQ(old.rfind(name + ".cut_search: ", 0), 0u) << old;
    EXPECT_NE(old.find("set search.cut_search"), std::string::npos) << old;
  }
  nlohmann::json j = nlohmann::json::parse(
      std::ifstream(testing::SourcePath("problems/root.json")));
  j["options"] = {{"search", {{"discrete_start", false}}}};
  const Problem file = ParseProblem(j);
  const SolveRequest from_file = BuildRequest(file, *MakeSolver("ceres"), {});
  EXPECT_FALSE(from_file.options.at("search.discrete_start").get<bool>());
  // A solver without the shared search ignores the block.
  EXPECT_NO_THROW(BuildRequest(file, *MakeSolver("nn_sa"), {}));
  j["options"]["search"] = {{"cuts", false}};
  EXPECT_EQ(
      Rejection(ParseProblem(j), "ipopt").rfind("options.search.cuts: ", 0),
      0u);
  j["options"] = {{"ipopt", {{"surface_path", false}}}};
  EXPECT_EQ(
      Rejection(ParseProblem(j), "ceres").rfind("ipopt.surface_path: ", 0), 0u);
}

// A search the branch and bound replaced is an error that names its key, on
// the command line and in a problem file.
TEST(SearchOptions, RemovedSearchesNameTheirKey) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/root.json"));
  nlohmann::json j = nlohmann::json::parse(
      std::ifstream(testing::SourcePath("problems/root.json")));
  const std::string set =
      Rejection(problem, "ipopt", {{"search.detour_start", "false"}});
  EXPECT_EQ(set.rfind("search.detour_start: removed; ", 0), 0u) << set;
  EXPECT_NE(set.find("search.proof"), std::string::npos) << set;
  j["options"] = {{"search", {{"detour_start", false}}}};
  const std::string file = Rejection(ParseProblem(j), "ceres");
  EXPECT_EQ(file.rfind("options.search.detour_start: removed; ", 0), 0u)
      << file;
}

// search.strategy=auto, the default, is the branch and bound on a cambered
// segment without a robot and the first stage plus searches elsewhere
// (GlobalByDefault); an unknown strategy names the shared key.
TEST(SearchOptions, AutoStrategyIsGlobalOnCamberedSegmentsOnly) {
  const auto ran_global = [](const std::string& part) {
    const Problem p = LoadProblem(testing::SourcePath(part));
    const SolveResult r = testing::SolveWith("ceres", p);
    return r.details.contains("search_global");
  };
  EXPECT_TRUE(ran_global("problems/middle.json"));
  EXPECT_FALSE(ran_global("problems/tip.json"));   // an elliptic cone
  EXPECT_FALSE(ran_global("problems/root.json"));  // a cylinder
  const Problem robot =
      LoadProblem(testing::SourcePath("problems/robot/middle.json"));
  EXPECT_FALSE(search::GlobalByDefault(robot));
  const Problem middle =
      LoadProblem(testing::SourcePath("problems/middle.json"));
  EXPECT_TRUE(search::GlobalByDefault(middle));
  const std::string old =
      Rejection(middle, "ipopt", {{"search.strategy", "default"}});
  EXPECT_EQ(old.rfind("search.strategy: ", 0), 0u) << old;
  EXPECT_NE(old.find("auto, search, global, none"), std::string::npos) << old;
}

}  // namespace
}  // namespace bladepath
