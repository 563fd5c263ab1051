// The seed's NN/SA procedure (nn_sa/) end to end: the stability control's
// effect, determinism, the quick start-point update, the loop cap, the
// literal Step three and the trace.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "nn_sa/nn_sa_solver.h"
#include "problems/metrics.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

Problem Cylinder(double radius, double dtheta, double dz = 2.0, int n = 22) {
  return ParseProblem(testing::CylinderProblemJson(radius, dtheta, dz, n));
}

SolveResult SolveNnSa(const Problem& problem,
                      const std::map<std::string, std::string>& set = {}) {
  return testing::SolveWith("nn_sa", problem, set);
}

// The stability control adds sub-steps only where one RK4 step would be
// unstable. At eq. 14's alpha and step 0.05, on the tip it never does
// (bit-identical); on the root it adds 117 sub-steps over 568 loops and
// moves E_l by 6e-7 (measured).
TEST(NnSaProcedure, StabilityControlBarelyChangesRootAndTip) {
  const std::map<std::string, std::string> rk4 = {{"nn_sa.reading", "rk4"},
                                                  {"nn_sa.step", "0.05"}};
  const std::map<std::string, std::string> stable = {
      {"nn_sa.reading", "rk4-stability"}, {"nn_sa.step", "0.05"}};
  for (const char* part : {"root", "tip"}) {
    Problem p = LoadProblem(
        testing::SourcePath(std::string("problems/") + part + ".json"));
    p.options = nlohmann::json::object();
    const SolveResult a = SolveNnSa(p, rk4);
    const SolveResult b = SolveNnSa(p, stable);
    EXPECT_EQ(b.status, SolveStatus::kConverged) << part;
    EXPECT_EQ(a.iterations, b.iterations) << part;
    EXPECT_NEAR(b.metrics.energy, a.metrics.energy, 1e-5) << part;
    EXPECT_LE(b.details.at("rhs_evaluations").get<long>(),
              a.details.at("rhs_evaluations").get<long>() * 13 / 10)
        << part;
    if (std::string(part) == "tip") {
      EXPECT_TRUE((a.waypoints.array() == b.waypoints.array()).all());
    }
  }
}

TEST(NnSaProcedure, SameInputGivesBitIdenticalWaypoints) {
  for (const char* part : {"root", "middle", "tip"}) {
    const Problem p = LoadProblem(
        testing::SourcePath(std::string("problems/") + part + ".json"));
    for (const char* quick : {"false", "true"}) {
      const std::map<std::string, std::string> set = {{"nn_sa.quick", quick}};
      const SolveResult a = SolveNnSa(p, set);
      const SolveResult b = SolveNnSa(p, set);
      ASSERT_EQ(a.waypoints.rows(), b.waypoints.rows());
      EXPECT_EQ(0, std::memcmp(a.waypoints.data(), b.waypoints.data(),
                               sizeof(double) * a.waypoints.size()))
          << part << " quick=" << quick;
      EXPECT_EQ(a.iterations, b.iterations);
    }
  }
}

TEST(NnSaProcedure, QuickVariantUpdatesFewerWaypointsInStepTwo) {
  const Problem p = Cylinder(0.95, 0.8 * M_PI);
  const SolveResult slow = SolveNnSa(p, {{"nn_sa.quick", "false"}});
  const SolveResult quick = SolveNnSa(p, {{"nn_sa.quick", "true"}});
  const int kc = slow.details.at("step_two_loops").get<int>();
  ASSERT_GT(kc, 1);
  // Without the update every free waypoint moves in every loop.
  EXPECT_EQ(slow.details.at("waypoint_updates").get<long>(),
            static_cast<long>(slow.iterations) * NumFree(p));
  EXPECT_LT(quick.details.at("waypoint_updates").get<long>(),
            static_cast<long>(quick.iterations) * NumFree(p));
}

TEST(NnSaProcedure, LoopCapEndsWithIterationLimit) {
  const Problem p = Cylinder(0.95, 0.8 * M_PI);
  const SolveResult r = SolveNnSa(p, {{"max_iterations", "25"}});
  EXPECT_EQ(r.status, SolveStatus::kIterationLimit);
  EXPECT_EQ(r.iterations, 25);
}

TEST(NnSaProcedure, LiteralStepThreeShortensBackIntoTheSolid) {
  // "Repeat moving all waypoints according to equation set (12)": on a
  // convex part the path straightens back through the solid.
  const Problem p = Cylinder(0.95, 0.6 * M_PI);
  const SolveResult r = SolveNnSa(p, {{"nn_sa.reading", "step-three-eq12"}});
  EXPECT_GT(r.metrics.max_penetration, 0.05);
}

TEST(NnSaProcedure, TraceHasOneRowPerLoop) {
  const Problem p = Cylinder(0.95, 0.4 * M_PI, 2.0, 10);
  const std::string file =
      (std::filesystem::temp_directory_path() / "nn_sa_trace_test.csv")
          .string();
  const SolveResult r = SolveNnSa(p, {{"nn_sa.trace", file}});
  std::ifstream in(file);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("K,step,T0,Tm,E,E_l,E_c,inside,start,x1,y1,z1", 0),
            0u);
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, r.iterations);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace bladepath
