// Conformance of every registered backend (after Drake's solvers/test/): the
// examples of solvers/test/path_examples.h run against each name that
// SolverNames() lists, judged by the shared metrics from the waypoints,
// never by a solver's own objective. Properties: status, optimum to a
// per-backend tolerance, penetration and surface gap, warm start, time
// limit and iteration limit (a face that answers NaN and a misfitting
// --init: solver_conformance_faults_test.cc).
//
// What a backend counts as an iteration (SolveResult::iterations, the unit
// of max_iterations): ipopt, Ipopt iterations summed over every NLP it
// solves (levels, starts, searches); ceres, trust-region iterations summed
// over every least-squares solve (stages, starts, searches, polish); nn_sa,
// loops of the seed's procedure; straight, none (0).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <tuple>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "problems/solver.h"
#include "solvers/registry.h"
#include "solvers/test/conformance.h"
#include "solvers/test/path_examples.h"

namespace bladepath {
namespace {

using testing::ConformanceExample;
using testing::Describe;
using testing::Feasible;
using testing::kFeasibleTol;
using testing::OnSurface;
using testing::PathExample;
using testing::Role;
using testing::RoleOf;
using testing::SolveWith;

// Ipopt and Ceres must reach the best known energy to kOptimumGap; nn_sa on
// one smooth face to kNearOptimumGap: the flow stops at a finite temperature
// whose sigmoid penalty holds waypoints about its width off the surface.
constexpr double kOptimiserTol = kOptimumGap;
constexpr double kNnSaGap = kNearOptimumGap;
// A warm start from an optimum whose basin is clear (one face) settles at once.
constexpr int kWarmIterationsOneFace = 5;
// ... and stays where it was, to this fraction of the part's size: an
// energy converged to a relative 1e-12 pins waypoints to about its root.
constexpr double kWarmMove = 1e-6;

// Holds for every backend and every run: a full path with the problem's
// ends, finite unless the status says numerical_error, and no feasible path
// below the best known optimum.
void ExpectWellFormed(const PathExample& e, const SolveResult& r) {
  const Problem& p = e.problem;
  ASSERT_EQ(r.waypoints.rows(), p.num_waypoints);
  if (r.status == SolveStatus::kNumericalError) return;
  ASSERT_TRUE(r.waypoints.allFinite()) << Describe(r);
  EXPECT_TRUE(r.waypoints.row(0).transpose() == p.start);
  EXPECT_TRUE(r.waypoints.row(p.num_waypoints - 1).transpose() == p.goal);
  // The shared metrics set the status: a broken constraint is infeasible.
  if (!ConstraintViolation(p, r.metrics).empty()) {
    EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  }
  if (Feasible(p, r)) {
    EXPECT_GE(r.metrics.energy, e.optimum_energy * (1 - kOptimiserTol))
        << "a feasible path below the optimum of " << e.optimum_source;
  }
}

// Where the optimum stays on one smooth face the paper's flow reaches it to
// kNnSaGap; on the cambered sections it stops at its loop limit far above
// it (see nn_sa's rows in tests/regression/baseline.csv), so no energy is
// claimed there.
bool OnOneSmoothFace(const PathExample& e) { return e.one_face; }

class SolverConformance
    : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {
 protected:
  void SetUp() override {
    const std::optional<Role> role = RoleOf(backend());
    ASSERT_TRUE(role.has_value())
        << "backend " << backend()
        << " has no role in tests/solvers/solver_conformance_test.cc (RoleOf)";
    role_ = *role;
    example_ = ConformanceExample(std::get<1>(GetParam()));
    // nn_sa and ceres_energy handle outside only: they refuse before
    // solving, naming the field, and nothing else is asked of them.
    if (testing::Refuses(*MakeSolver(backend()), example_.problem)) {
      try {
        SolveWith(backend(), example_.problem);
        ADD_FAILURE() << "no refusal";
      } catch (const InputError& e) {
        EXPECT_EQ(e.field(), "feasibility");
      }
      GTEST_SKIP() << backend() << " refuses " << example_.name;
    }
  }
  const std::string& backend() const { return std::get<0>(GetParam()); }

  Role role_ = Role::kOptimiser;
  PathExample example_;
};

// An optimiser's result: a success at the optimum, feasible.
void ExpectAtTheOptimum(const PathExample& e, const SolveResult& r) {
  EXPECT_TRUE(IsSuccess(r.status));
  EXPECT_NEAR(r.metrics.energy, e.optimum_energy,
              kOptimiserTol * e.optimum_energy);
  EXPECT_LE(r.metrics.max_penetration, kFeasibleTol);
  if (OnSurface(e.problem)) {
    EXPECT_LE(r.metrics.max_surface_gap, kFeasibleTol);
  }
}

// Where the paper's flow, at its defaults, is known to end inside the part
// (docs/nn_sa.md, "every part at the defaults"): on the deep cylinders Step
// two never ends, since the straight line passes near the axis, far deeper
// than the penalty's width; on the flatback and the detour case eq. 14's
// small alpha cools the network before the waypoints escape. Asserted as
// it stands, so that a fix shows up here.
bool NnSaKnownToEndInside(const PathExample& e) {
  return e.name == "cylinder_0p95pi_outside" ||
         e.name == "cylinder_0p95pi_on_surface" ||
         e.name == "middle_flatback" || e.name == "middle_detour_on_surface";
}

// What the paper's flow achieves: it stops converged or at its loop limit
// (its own word), outside the part (but where NnSaKnownToEndInside, then
// infeasible), and near the optimum on one smooth face.
void ExpectNnSaOutcome(const PathExample& e, const SolveResult& r) {
  EXPECT_TRUE(testing::OwnStatus(r) == SolveStatus::kConverged ||
              testing::OwnStatus(r) == SolveStatus::kIterationLimit);
  if (NnSaKnownToEndInside(e)) {
    EXPECT_GT(r.metrics.max_penetration, kFeasibleTol)
        << "nn_sa now ends outside: remove it from NnSaKnownToEndInside";
    EXPECT_EQ(r.status, SolveStatus::kInfeasible);
    return;
  }
  EXPECT_LE(r.metrics.max_penetration, kFeasibleTol);
  if (OnOneSmoothFace(e)) {
    EXPECT_EQ(r.status, SolveStatus::kConverged);
    EXPECT_LE(r.metrics.energy, e.optimum_energy * (1 + kNnSaGap));
  }
}

// A penalty method ends as its minimisation does (its own status); a
// feasible end cannot lie below the optimum, and an infeasible one is
// reported infeasible (ExpectWellFormed).
void ExpectPenaltyOutcome(const SolveResult& r) {
  EXPECT_TRUE(IsSuccess(testing::OwnStatus(r)) ||
              testing::OwnStatus(r) == SolveStatus::kIterationLimit);
  EXPECT_TRUE(r.waypoints.allFinite());
}

// A cold or straight-line start: what each role promises of its end.
void ExpectOutcome(Role role, const PathExample& e, const SolveResult& r) {
  if (role == Role::kOptimiser) ExpectAtTheOptimum(e, r);
  if (role == Role::kHeuristic) ExpectNnSaOutcome(e, r);
  if (role == Role::kPenalty) ExpectPenaltyOutcome(r);
}

TEST_P(SolverConformance, ReachesTheOptimum) {
  const PathExample& e = example_;
  const Problem& p = e.problem;
  const SolveResult r = SolveWith(backend(), p);
  SCOPED_TRACE(Describe(r) + "; E* = " + std::to_string(e.optimum_energy) +
               " from " + e.optimum_source);
  ExpectWellFormed(e, r);
  switch (role_) {
    case Role::kOptimiser:
      ExpectAtTheOptimum(e, r);
      break;
    case Role::kHeuristic:
      ExpectNnSaOutcome(e, r);
      break;
    case Role::kBaseline:
      // Eq. 15 as it is: the unconstrained minimum of E, so no optimum lies
      // below it, and every example's straight line runs through the part.
      EXPECT_TRUE(r.waypoints == StraightLinePath(p));
      EXPECT_EQ(r.iterations, 0);
      EXPECT_LE(r.metrics.energy, e.optimum_energy);
      EXPECT_GT(r.metrics.max_penetration, 0.0);
      EXPECT_EQ(r.status, SolveStatus::kInfeasible);
      break;
    case Role::kPenalty:
      ExpectPenaltyOutcome(r);
      break;
  }
}

TEST_P(SolverConformance, SameInputSameResult) {
  const SolveResult a = SolveWith(backend(), example_.problem);
  const SolveResult b = SolveWith(backend(), example_.problem);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  ASSERT_EQ(a.waypoints.rows(), b.waypoints.rows());
  EXPECT_TRUE((a.waypoints.array() == b.waypoints.array()).all());
}

// --init from the backend's own previous result.
TEST_P(SolverConformance, WarmStartsFromItsOwnResult) {
  const PathExample& e = example_;
  const SolveResult cold = SolveWith(backend(), e.problem);
  ASSERT_EQ(cold.waypoints.rows(), e.problem.num_waypoints);
  const SolveResult warm = SolveWith(backend(), e.problem, {}, cold.waypoints);
  SCOPED_TRACE("cold: " + Describe(cold) + "; warm: " + Describe(warm));
  ExpectWellFormed(e, warm);
  switch (role_) {
    case Role::kOptimiser:
      ExpectAtTheOptimum(e, warm);
      EXPECT_LE(warm.metrics.energy, cold.metrics.energy * (1 + 1e-9));
      EXPECT_LE(warm.iterations, cold.iterations);
      // On the cambered sections both backends run their whole search
      // again from the optimum, so only "no more" is asked there.
      if (OnOneSmoothFace(e)) {
        EXPECT_LE(warm.iterations, kWarmIterationsOneFace);
        EXPECT_LE(LargestWaypointDistance(warm.waypoints, cold.waypoints),
                  kWarmMove * e.problem.Size());
      }
      break;
    case Role::kHeuristic:
      // The flow restarts its temperature schedule: a warm start is no
      // cheaper and may end a little higher, within the same gap. From a
      // result stalled far off the part it may end with waypoints inside
      // (the flatback), so nothing more than the status is claimed there.
      if (OnOneSmoothFace(e)) {
        ExpectNnSaOutcome(e, warm);
      } else {
        EXPECT_TRUE(testing::OwnStatus(warm) == SolveStatus::kConverged ||
                    testing::OwnStatus(warm) == SolveStatus::kIterationLimit);
      }
      break;
    case Role::kBaseline:
      EXPECT_TRUE(warm.waypoints == cold.waypoints);
      EXPECT_EQ(warm.status, cold.status);
      break;
    case Role::kPenalty:
      ExpectPenaltyOutcome(warm);
      break;
  }
}

// --init with the seed's straight line (eq. 15), a poor start.
TEST_P(SolverConformance, WarmStartsFromTheStraightLine) {
  const PathExample& e = example_;
  const Path line = StraightLinePath(e.problem);
  const SolveResult r = SolveWith(backend(), e.problem, {}, line);
  SCOPED_TRACE(Describe(r));
  ExpectWellFormed(e, r);
  if (role_ == Role::kBaseline) {
    EXPECT_TRUE(r.waypoints == line);
  } else {
    ExpectOutcome(role_, e, r);
  }
}

TEST_P(SolverConformance, TinyTimeLimitStopsQuickly) {
  const PathExample& e = example_;
  const SolveResult r =
      SolveWith(backend(), e.problem, {{"max_time_s", "1e-6"}});
  SCOPED_TRACE(Describe(r));
  ExpectWellFormed(e, r);
  // A generous bound: returning at all, not speed, is the point.
  EXPECT_LT(r.wall_time_ms, 10000.0);
  if (role_ == Role::kBaseline) {
    EXPECT_EQ(r.status, SolveStatus::kInfeasible);  // no budget to spend
    return;
  }
  EXPECT_TRUE(testing::OwnStatus(r) == SolveStatus::kTimeLimit ||
              IsSuccess(testing::OwnStatus(r)));
  // A local optimiser stops on its projected start: nothing inside.
  if (role_ == Role::kOptimiser) {
    EXPECT_LE(r.metrics.max_penetration, kFeasibleTol);
  }
}

TEST_P(SolverConformance, OneIterationLimit) {
  const PathExample& e = example_;
  const SolveResult r =
      SolveWith(backend(), e.problem, {{"max_iterations", "1"}});
  SCOPED_TRACE(Describe(r));
  ExpectWellFormed(e, r);
  EXPECT_GE(r.iterations, 0);
  EXPECT_LE(r.iterations, 1);
  if (role_ == Role::kBaseline) {
    EXPECT_EQ(r.status, SolveStatus::kInfeasible);
    return;
  }
  EXPECT_TRUE(testing::OwnStatus(r) == SolveStatus::kIterationLimit ||
              IsSuccess(testing::OwnStatus(r)));
  if (role_ == Role::kOptimiser) {
    EXPECT_LE(r.metrics.max_penetration, kFeasibleTol);
  }
}

std::string ExampleParamName(
    const ::testing::TestParamInfo<std::tuple<std::string, std::string>>& i) {
  return std::get<0>(i.param) + "_" + std::get<1>(i.param);
}

INSTANTIATE_TEST_SUITE_P(
    Backends, SolverConformance,
    ::testing::Combine(::testing::ValuesIn(SolverNames()),
                       ::testing::ValuesIn(testing::ConformanceExampleNames())),
    ExampleParamName);

// ------------------------------------------------- the suite's own pieces

TEST(ConformanceSuite, EveryRegisteredBackendHasARole) {
  for (const std::string& name : SolverNames()) {
    EXPECT_TRUE(RoleOf(name).has_value()) << name;
  }
}

// Each example's optimum lies above the unconstrained minimum (the straight
// line's energy), and the cylinders' agree with the shared closed form.
TEST(ConformanceSuite, ExamplesAreConsistent) {
  for (const std::string& name : testing::ConformanceExampleNames()) {
    SCOPED_TRACE(name);
    const PathExample e = ConformanceExample(name);
    EXPECT_EQ(e.name, name);
    EXPECT_TRUE(std::isfinite(e.optimum_energy));
    const Path line = StraightLinePath(e.problem);
    EXPECT_GT(e.optimum_energy, PathEnergy(line));
    double closed = 0.0;
    if (ClosedFormOptimalEnergy(e.problem, &closed)) {
      EXPECT_TRUE(e.closed_form);
      EXPECT_DOUBLE_EQ(e.optimum_energy, closed);
    }
  }
  EXPECT_THROW(ConformanceExample("no_such_example"), std::invalid_argument);
  EXPECT_THROW(
      testing::CommittedBestEnergy("tests/regression/baseline.csv", "nope"),
      std::runtime_error);
}

}  // namespace
}  // namespace bladepath
