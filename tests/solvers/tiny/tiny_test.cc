// The tiny backend run by search::Solve: the closed-form cylinder optimum
// under each first stage, its declared shared options and its details.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using testing::RelativeError;
using testing::SolveWith;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 0.95;
constexpr double kDtheta = 0.9 * kPi;
constexpr double kDz = 1.5;
constexpr int kN = 25;

Problem TinyCylinder() {
  return ParseProblem(testing::CylinderProblemJson(kRadius, kDtheta, kDz, kN));
}

bool Declares(const std::string& key) {
  for (const OptionSpec& spec : MakeSolver("tiny")->option_specs()) {
    if (spec.key == key) return true;
  }
  return false;
}

TEST(TinyBackend, DeclaresTheSharedOptionsSearchSolveReads) {
  EXPECT_TRUE(Declares("search.strategy"));
  EXPECT_TRUE(Declares("search.first_stage"));
  EXPECT_TRUE(Declares("search.surface_path"));
  EXPECT_TRUE(Declares("search.cut_search"));
  // No settled-result cache.
  EXPECT_FALSE(Declares("search.reuse_settled"));
}

// Every first stage ends at the closed-form optimum, judged by the shared
// metric; the details name the start search::Solve chose.
TEST(TinyBackend, EachFirstStageReachesTheCylinderOptimum) {
  const Problem p = TinyCylinder();
  const double e_star = CylinderOptimalEnergy(kRadius, kDtheta, kDz, kN);
  for (const std::string stage :
       {"auto", "projected", "levels", "multistart"}) {
    SCOPED_TRACE(stage);
    const SolveResult r = SolveWith("tiny", p, {{"search.first_stage", stage}});
    EXPECT_EQ(r.status, SolveStatus::kConverged) << StatusName(r.status);
    EXPECT_LE(std::abs(RelativeError(r.metrics.energy, e_star)), 1e-8);
    EXPECT_LE(r.metrics.max_penetration, kFeasibilityTolerance);
    const std::string init = r.details.at("init");
    if (stage == "multistart") {
      // The projected start alone where it settles which way round.
      EXPECT_TRUE(init == "multistart" || init == "projected") << init;
    } else {
      EXPECT_EQ(init, stage == "levels" ? "levels" : "projected");
    }
    EXPECT_TRUE(r.details.at("settled").get<bool>());
    EXPECT_GT(r.iterations, 0);
  }
}

TEST(TinyBackend, AloneStartsFromTheStraightLine) {
  const Problem p = TinyCylinder();
  const SolveResult r = SolveWith("tiny", p, {{"search.strategy", "none"}});
  EXPECT_EQ(r.details.at("init"), "straight");
  EXPECT_LE(
      std::abs(RelativeError(r.metrics.energy,
                             CylinderOptimalEnergy(kRadius, kDtheta, kDz, kN))),
      1e-8);
}

TEST(TinyBackend, WarmStartOfTheWrongSizeIsAnInputErrorNamingInit) {
  const Problem p = TinyCylinder();
  const Path wrong = Path::Zero(kN - 1, 3);
  try {
    SolveWith("tiny", p, {}, wrong);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("init"), std::string::npos)
        << e.what();
  }
}

// The least squares has no rows for a robot's sets: it refuses rather than
// return a path that keeps the limits only by chance.
TEST(TinyBackend, RefusesARobotProblemNamingTheRobotField) {
  Problem p = TinyCylinder();
  Robot robot;
  robot.step_max = 0.2;
  robot.foot_radius = 0.05;
  robot.foot_tolerance = 0.002;
  p.robot = robot;
  try {
    SolveWith("tiny", p, {});
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.field()), "robot") << e.what();
  }
}

}  // namespace
}  // namespace bladepath
