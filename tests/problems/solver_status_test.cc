// The statusing rules of Solver::Solve: the shared metrics set the final
// status, and a solver refuses a problem it cannot handle before solving.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "compare/suite.h"
#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using testing::StubSolver;

// Radius 1, start and goal on the side: the straight line cuts the solid.
Problem Cylinder(const std::string& feasibility) {
  return ParseProblem(
      testing::CylinderProblemJson(1.0, 0.5 * M_PI, 1.0, 5, feasibility));
}

// The waypoints pushed radially to distance `radius` from the axis.
Path AtRadius(const Problem& p, double radius) {
  Path path = StraightLinePath(p);
  for (Eigen::Index i = 1; i + 1 < path.rows(); ++i) {
    const double r = std::hypot(path(i, 0), path(i, 1));
    path(i, 0) *= radius / r;
    path(i, 1) *= radius / r;
  }
  return path;
}

SolveResult StubRun(const Problem& p, const Path& path, SolveStatus status) {
  return StubSolver(path, status).Solve(p, SolveRequest());
}

TEST(SolverStatus, PenetrationOverToleranceIsInfeasibleWhateverTheFlag) {
  const Problem p = Cylinder("outside");
  const Path inside = StraightLinePath(p);
  for (SolveStatus flag :
       {SolveStatus::kConverged, SolveStatus::kAcceptable,
        SolveStatus::kIterationLimit, SolveStatus::kTimeLimit}) {
    const SolveResult r = StubRun(p, inside, flag);
    EXPECT_EQ(r.status, SolveStatus::kInfeasible) << StatusName(flag);
    EXPECT_EQ(r.details.at("solver_status"), StatusName(flag));
    EXPECT_EQ(r.details.at("constraint_violation")
                  .get<std::string>()
                  .rfind("max_penetration ", 0),
              0u);
  }
}

TEST(SolverStatus, ToleranceIsTheSharedConstant) {
  const Problem p = Cylinder("outside");
  const double tol = kFeasibilityTolerance;
  const SolveResult within =
      StubRun(p, AtRadius(p, 1.0 - 0.5 * tol), SolveStatus::kConverged);
  EXPECT_EQ(within.status, SolveStatus::kConverged);
  EXPECT_FALSE(within.details.contains("solver_status"));
  EXPECT_FALSE(within.details.contains("constraint_violation"));
  const SolveResult beyond =
      StubRun(p, AtRadius(p, 1.0 - 2.0 * tol), SolveStatus::kConverged);
  EXPECT_EQ(beyond.status, SolveStatus::kInfeasible);
}

TEST(SolverStatus, SurfaceGapCountsOnlyOnSurface) {
  const Path off = AtRadius(Cylinder("outside"), 1.1);
  EXPECT_EQ(StubRun(Cylinder("outside"), off, SolveStatus::kConverged).status,
            SolveStatus::kConverged);
  const SolveResult r =
      StubRun(Cylinder("on_surface"), off, SolveStatus::kConverged);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  EXPECT_EQ(r.details.at("constraint_violation")
                .get<std::string>()
                .rfind("max_surface_gap ", 0),
            0u);
  const Path on = AtRadius(Cylinder("outside"), 1.0);
  EXPECT_EQ(StubRun(Cylinder("on_surface"), on, SolveStatus::kConverged).status,
            SolveStatus::kConverged);
}

TEST(SolverStatus, NumericalErrorAndInfeasibleKeepTheirWord) {
  const Problem p = Cylinder("outside");
  const Path inside = StraightLinePath(p);
  const SolveResult error = StubRun(p, inside, SolveStatus::kNumericalError);
  EXPECT_EQ(error.status, SolveStatus::kNumericalError);
  EXPECT_FALSE(error.details.contains("solver_status"));
  EXPECT_TRUE(error.details.contains("constraint_violation"));
  EXPECT_EQ(StubRun(p, inside, SolveStatus::kInfeasible).status,
            SolveStatus::kInfeasible);
}

TEST(SolverStatus, RefusesAnUnhandledFeasibilityBeforeSolving) {
  const Problem p = Cylinder("on_surface");
  const StubSolver outside_only(AtRadius(p, 1.0), SolveStatus::kConverged,
                                Capabilities{{Feasibility::kOutside}});
  try {
    outside_only.Solve(p, SolveRequest());
    FAIL() << "no refusal";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "feasibility");
    EXPECT_STREQ(e.what(), "feasibility: stub does not handle on_surface");
  }
  EXPECT_EQ(outside_only.calls, 0);
  outside_only.Solve(Cylinder("outside"), SolveRequest());
  EXPECT_EQ(outside_only.calls, 1);
}

TEST(SolverStatus, PenaltySolversRefuseOnSurface) {
  const Problem p = Cylinder("on_surface");
  for (const char* name : {"nn_sa", "ceres_energy"}) {
    try {
      testing::SolveWith(name, p);
      FAIL() << name << " solved an on_surface problem";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), std::string("feasibility: ") + name +
                                           " does not handle on_surface");
    }
  }
}

// End to end: nn_sa "converges" 20 cm inside bench s7-13; the CLI now says
// infeasible and exits 3, and refuses an on_surface file with exit 2.
int Cli(const std::string& args) {
  const int rc = std::system(
      (std::string(BLADEPATH_CLI) + " " + args + " >/dev/null 2>&1").c_str());
  return WEXITSTATUS(rc);
}

TEST(SolverStatus, CliExitCodes) {
  EXPECT_EQ(Cli("solve " +
                testing::SourcePath("problems/bench/cambered-s7-13-N30.json") +
                " --solver nn_sa"),
            3);
  EXPECT_EQ(Cli("solve " +
                testing::SourcePath("problems/extra/middle-on_surface.json") +
                " --solver nn_sa"),
            2);
}

// A suite plans no run its solver would refuse, and keeps the reason.
TEST(SolverStatus, SuiteSkipsRefusedPairs) {
  const std::string file =
      ::testing::TempDir() + "/refused_suite." + std::to_string(getpid());
  std::ofstream(file) << nlohmann::json{
      {"name", "refused"},
      {"problems",
       {testing::SourcePath("problems/extra/middle-on_surface.json"),
        testing::SourcePath("problems/root.json")}},
      {"solvers", {{{"solver", "straight"}}, {{"solver", "nn_sa"}}}},
      {"repeats", 1}};
  const compare::Suite suite = compare::LoadSuite(file);
  std::filesystem::remove(file);
  ASSERT_EQ(suite.refused.size(), 1u);
  EXPECT_EQ(suite.refused.begin()->first,
            std::make_pair(size_t{0}, std::string("nn_sa")));
  EXPECT_EQ(suite.refused.begin()->second,
            "feasibility: nn_sa does not handle on_surface");
  const std::vector<compare::PlannedRun> runs = compare::PlanRuns(suite);
  ASSERT_EQ(runs.size(), 3u);
  for (const compare::PlannedRun& r : runs) {
    EXPECT_FALSE(r.solver.solver == "nn_sa" &&
                 r.problem == "middle-on_surface");
  }
}

}  // namespace
}  // namespace bladepath
