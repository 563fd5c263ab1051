// The shared search options: declared and read once for every backend.

#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "problems/problem.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// The shared search options are spelled search.<key> for every backend, on
// the command line and in a problem file's "search" block; a per-backend
// spelling is an error that names the shared key.
TEST(SearchOptions, ReadOnceForEveryBackend) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/root.json"));
  for (const std::string name : {"ipopt", "ceres"}) {
    const std::unique_ptr<Solver> solver = MakeSolver(name);
    const SolveRequest r =
        BuildRequest(problem, *solver, {{"search.cut_search", "false"}});
    EXPECT_FALSE(r.options.at("search.cut_search").get<bool>()) << name;
    EXPECT_TRUE(r.options.at("search.detour_start").get<bool>()) << name;
    try {
      BuildRequest(problem, *solver, {{name + ".cut_search", "false"}});
      ADD_FAILURE() << name << " accepted " << name << ".cut_search";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), name + ".cut_search");
      EXPECT_NE(std::string(e.what()).find("search.cut_search"),
                std::string::npos)
          << e.what();
    }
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
  const Problem bad = ParseProblem(j);
  try {
    BuildRequest(bad, *MakeSolver("ipopt"), {});
    ADD_FAILURE() << "accepted options.search.cuts";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "options.search.cuts");
  }
  j["options"] = {{"ipopt", {{"surface_path", false}}}};
  const Problem old = ParseProblem(j);
  try {
    BuildRequest(old, *MakeSolver("ceres"), {});
    ADD_FAILURE() << "accepted options.ipopt.surface_path";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ipopt.surface_path");
  }
}

}  // namespace
}  // namespace bladepath
