// nn_sa's readings (nn_sa/readings.h): each name runs, each removed key
// fails naming what replaces it, and a reading's settings are refused under
// another reading.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <string>

#include "nn_sa/alpha.h"
#include "nn_sa/readings.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using Settings = std::map<std::string, std::string>;

Problem SmallCylinder() {
  return ParseProblem(testing::CylinderProblemJson(0.95, 0.6 * M_PI, 2.0, 12));
}

SolveResult SolveShort(const Problem& p, Settings set) {
  set.emplace("max_iterations", "40");
  const std::unique_ptr<Solver> solver = MakeSolver("nn_sa");
  return solver->Solve(p, BuildRequest(p, *solver, set));
}

// The field and message of the InputError `set` raises ("" if none).
std::pair<std::string, std::string> ErrorOf(const Settings& set) {
  const Problem p = SmallCylinder();
  try {
    SolveShort(p, set);
  } catch (const InputError& e) {
    return {e.field(), e.what()};
  }
  return {"", ""};
}

TEST(NnSaReadings, EveryReadingRunsAndIsReported) {
  const Problem p = SmallCylinder();
  const SolveResult base = SolveShort(p, {});
  EXPECT_EQ(base.details.at("reading").get<std::string>(),
            nn_sa::kDefaultReading);
  for (const std::string& name : nn_sa::ReadingNames()) {
    const SolveResult r = SolveShort(p, {{"nn_sa.reading", name}});
    EXPECT_EQ(r.details.at("reading").get<std::string>(), name);
    EXPECT_TRUE(r.waypoints.allFinite()) << name;
    // Each reading other than the default changes something: the path,
    // or (eq14-sum) the alpha it anneals with.
    if (name == nn_sa::kDefaultReading) continue;
    const bool same_path =
        r.iterations == base.iterations &&
        (r.waypoints.array() == base.waypoints.array()).all();
    EXPECT_FALSE(same_path && r.details.at("alpha") == base.details.at("alpha"))
        << name;
  }
}

TEST(NnSaReadings, Eq14SumChangesAlphaOnly) {
  const Problem p = SmallCylinder();
  const SolveResult sum = SolveShort(p, {{"nn_sa.reading", "eq14-sum"}});
  EXPECT_NEAR(sum.details.at("alpha").get<double>(),
              nn_sa::CurvatureAlpha(p, nn_sa::AlphaForm::kSum), 1e-15);
}

TEST(NnSaReadings, AtMostFifteenOptions) {
  EXPECT_LE(MakeSolver("nn_sa")->option_specs().size(), 15u);
}

// Each removed key fails naming its field and what replaces it.
TEST(NnSaReadings, RemovedKeysNameTheirReading) {
  const std::pair<Settings, std::string> cases[] = {
      {{{"nn_sa.integrator", "rk4"}}, "nn_sa.reading=rk4"},
      {{{"nn_sa.integrator", "dopri5"}}, "nn_sa.reading=ode45 (the default)"},
      {{{"nn_sa.step_control", "stability"}}, "nn_sa.reading=rk4-stability"},
      {{{"nn_sa.flow", "covariant"}}, "nn_sa.reading=covariant"},
      {{{"nn_sa.step_three", "eq12"}}, "nn_sa.reading=step-three-eq12"},
      {{{"nn_sa.step_three", "inside_test"}},
       "nn_sa.reading=step-three-inside-test"},
      {{{"nn_sa.clock", "time"}}, "nn_sa.reading=clock-time"},
      {{{"nn_sa.face_temperature", "uniform"}},
       "nn_sa.reading=uniform-face-temperature"},
      {{{"nn_sa.alpha_form", "sum"}}, "nn_sa.reading=eq14-sum"},
      {{{"nn_sa.alpha_preset", "middle"}}, "nn_sa.alpha=0.57"},
      {{{"nn_sa.substeps", "3"}}, "nn_sa.reading=rk4-stability"},
  };
  for (const auto& [set, use] : cases) {
    const std::string key = set.begin()->first;
    const auto [field, message] = ErrorOf(set);
    EXPECT_EQ(field, key);
    EXPECT_EQ(message.rfind(key + ": removed; use " + use, 0), 0u) << message;
  }
  const auto [field, message] = ErrorOf({{"nn_sa.stable_loops", "5"}});
  EXPECT_EQ(field, "nn_sa.stable_loops");
  EXPECT_EQ(message,
            "nn_sa.stable_loops: removed; held fixed: Step three ends after "
            "the paper's 10 stable loops");
}

TEST(NnSaReadings, SettingsBelongToTheirReading) {
  const auto [field, message] =
      ErrorOf({{"nn_sa.reading", "rk4"}, {"nn_sa.rtol", "1e-4"}});
  EXPECT_EQ(field, "nn_sa.rtol");
  EXPECT_NE(message.find("nn_sa.reading=ode45"), std::string::npos) << message;
  EXPECT_EQ(ErrorOf({{"nn_sa.covariant_step", "0.1"}}).first,
            "nn_sa.covariant_step");
  EXPECT_EQ(
      ErrorOf({{"nn_sa.reading", "covariant"}, {"nn_sa.covariant_step", "0.1"}})
          .first,
      "");
  EXPECT_EQ(ErrorOf({{"nn_sa.reading", "sideways"}}).first, "nn_sa.reading");
  EXPECT_EQ(ErrorOf({{"nn_sa.rtol", "0"}}).first, "nn_sa.rtol");
  EXPECT_EQ(
      ErrorOf({{"nn_sa.reading", "rk4-stability"}, {"nn_sa.rtol", "1e-3"}})
          .first,
      "nn_sa.rtol");
}

TEST(NnSaReadings, RtolTightensTheDefaultIntegration) {
  const Problem p = SmallCylinder();
  const SolveResult loose = SolveShort(p, {});
  const SolveResult tight = SolveShort(p, {{"nn_sa.rtol", "1e-6"}});
  EXPECT_GT(tight.details.at("rhs_evaluations").get<long>(),
            loose.details.at("rhs_evaluations").get<long>());
}

}  // namespace
}  // namespace bladepath
