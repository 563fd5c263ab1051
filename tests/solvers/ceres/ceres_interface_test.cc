// The Ceres backend's interface: termination types mapped to statuses, the
// common budgets, option errors, the linear solver's choice and override,
// warm starts and the command line.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <string>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/ceres/ceres_internal.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using Settings = std::map<std::string, std::string>;

SolveResult SolveWithCeres(const Problem& problem, const Settings& set = {},
                           const std::optional<Path>& init = std::nullopt) {
  return testing::SolveWith("ceres", problem, set, init);
}

TEST(CeresStatus, TerminationTypesMap) {
  using ceres_backend::MapTermination;
  EXPECT_EQ(MapTermination(ceres::CONVERGENCE, false), SolveStatus::kConverged);
  EXPECT_EQ(MapTermination(ceres::USER_SUCCESS, false),
            SolveStatus::kConverged);
  EXPECT_EQ(MapTermination(ceres::NO_CONVERGENCE, false),
            SolveStatus::kIterationLimit);
  EXPECT_EQ(MapTermination(ceres::NO_CONVERGENCE, true),
            SolveStatus::kTimeLimit);
  EXPECT_EQ(MapTermination(ceres::FAILURE, false),
            SolveStatus::kNumericalError);
  EXPECT_EQ(MapTermination(ceres::USER_FAILURE, false),
            SolveStatus::kNumericalError);
}

TEST(CeresStatus, CommonBudgetsAreHonoured) {
  const Problem problem =
      ParseProblem(testing::CylinderProblemJson(0.95, 0.8 * M_PI, 2.0, 100));
  const SolveResult few = SolveWithCeres(problem, {{"max_iterations", "3"}});
  EXPECT_EQ(few.status, SolveStatus::kIterationLimit);
  EXPECT_LE(few.iterations, 3);
  const SolveResult none = SolveWithCeres(problem, {{"max_time_s", "1e-9"}});
  EXPECT_EQ(none.status, SolveStatus::kTimeLimit);
  // Whatever stopped it, no waypoint is left inside.
  EXPECT_LE(few.metrics.max_penetration, 1e-9);
  EXPECT_LE(none.metrics.max_penetration, 1e-9);
}

TEST(CeresOptions, BadValuesNameTheField) {
  const Problem problem =
      ParseProblem(testing::CylinderProblemJson(0.95, 1.0, 1.0, 20));
  const std::unique_ptr<Solver> solver = MakeSolver("ceres");
  try {
    BuildRequest(problem, *solver, {{"ceres.linear_solver", "cholmod"}});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ceres.linear_solver");
  }
  EXPECT_THROW(BuildRequest(problem, *solver, {{"ceres.no_such_key", "1"}}),
               InputError);
  try {
    SolveRequest request =
        BuildRequest(problem, *solver, {{"ceres.initial_weight", "-1"}});
    const SolveResult r = solver->Solve(problem, request);
    FAIL() << "no error, status " << StatusName(r.status);
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "ceres.initial_weight");
  }
}

TEST(CeresLinearSolver, ChosenBySizeAndOverridable) {
  using ceres_backend::ChooseLinearSolver;
  EXPECT_EQ(ChooseLinearSolver("auto", 9, 12), ceres::DENSE_NORMAL_CHOLESKY);
  EXPECT_EQ(ChooseLinearSolver("auto", 12, 12), ceres::DENSE_NORMAL_CHOLESKY);
  EXPECT_EQ(ChooseLinearSolver("auto", 13, 12), ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_EQ(ChooseLinearSolver("dense_qr", 10000, 12), ceres::DENSE_QR);
  EXPECT_EQ(ChooseLinearSolver("sparse_normal_cholesky", 3, 12),
            ceres::SPARSE_NORMAL_CHOLESKY);
  EXPECT_THROW(ChooseLinearSolver("lu", 3, 12), InputError);

  // End to end: the default at N = 150 is sparse; every override reaches
  // the same optimum.
  const Problem problem =
      ParseProblem(testing::CylinderProblemJson(0.95, 0.9 * M_PI, 1.0, 150));
  const double expected = CylinderOptimalEnergy(0.95, 0.9 * M_PI, 1.0, 150);
  const SolveResult by_default = SolveWithCeres(problem);
  EXPECT_EQ(by_default.details.at("linear_solver"), "SPARSE_NORMAL_CHOLESKY");
  for (const auto& [name, ceres_name] : std::map<std::string, std::string>{
           {"dense_qr", "DENSE_QR"},
           {"dense_normal_cholesky", "DENSE_NORMAL_CHOLESKY"},
           {"sparse_normal_cholesky", "SPARSE_NORMAL_CHOLESKY"}}) {
    const SolveResult r =
        SolveWithCeres(problem, {{"ceres.linear_solver", name}});
    EXPECT_EQ(r.details.at("linear_solver"), ceres_name);
    EXPECT_EQ(r.status, SolveStatus::kConverged) << name;
    EXPECT_NEAR(r.metrics.energy, expected, 1e-8 * expected) << name;
  }
}

TEST(CeresWarmStart, FromOptimumStaysAndIsCheap) {
  const Problem problem =
      ParseProblem(testing::CylinderProblemJson(0.95, 0.85 * M_PI, 2.0, 300));
  const SolveResult cold = SolveWithCeres(problem);
  ASSERT_EQ(cold.status, SolveStatus::kConverged);
  const SolveResult warm = SolveWithCeres(problem, {}, cold.waypoints);
  EXPECT_EQ(warm.status, SolveStatus::kConverged);
  EXPECT_EQ(warm.details.at("init"), "warm_start");
  EXPECT_LT(warm.iterations, cold.iterations);
  EXPECT_NEAR(warm.metrics.energy, cold.metrics.energy,
              1e-10 * cold.metrics.energy);
  // A warm start from the seed's straight line still reaches the optimum.
  const SolveResult from_line =
      SolveWithCeres(problem, {}, StraightLinePath(problem));
  const double expected = CylinderOptimalEnergy(0.95, 0.85 * M_PI, 2.0, 300);
  EXPECT_NEAR(from_line.metrics.energy, expected, 1e-8 * expected);
}

TEST(CeresWarmStart, WrongSizeIsAnInputError) {
  const Problem problem =
      ParseProblem(testing::CylinderProblemJson(0.95, 1.0, 1.0, 20));
  const Path short_path = Path::Zero(5, 3);
  try {
    SolveWithCeres(problem, {}, short_path);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "init");
  }
}

// End to end through the CLI: solve, then warm-start from the result file.
TEST(CeresCli, SolveThenWarmStartFromResultFile) {
  const std::string out = ::testing::TempDir() + "ceres_root_result.json";
  const std::string problem = testing::SourcePath("problems/root.json");
  const std::string cli = BLADEPATH_CLI;
  ASSERT_EQ(std::system((cli + " solve " + problem + " --solver ceres --out " +
                         out + " > /dev/null")
                            .c_str()),
            0);
  const std::string warm = out + ".warm.json";
  ASSERT_EQ(std::system((cli + " solve " + problem + " --solver ceres --init " +
                         out + " --out " + warm + " > /dev/null")
                            .c_str()),
            0);
  std::ifstream in(warm);
  const nlohmann::json result = nlohmann::json::parse(in);
  EXPECT_EQ(result.at("status"), "converged");
  EXPECT_EQ(result.at("details").at("init"), "warm_start");
  std::ifstream in0(out);
  const nlohmann::json first = nlohmann::json::parse(in0);
  EXPECT_NEAR(result.at("energy").get<double>(),
              first.at("energy").get<double>(),
              1e-10 * first.at("energy").get<double>());
}

}  // namespace
}  // namespace bladepath
