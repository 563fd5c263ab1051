// Conformance of every registered backend (after Drake's solvers/test/): the
// examples of solvers/test/path_examples.h run against each name that
// SolverNames() lists, judged by the shared metrics from the waypoints,
// never by a solver's own objective. Properties: status, optimum to a
// per-backend tolerance, penetration and surface gap, warm start, time
// limit, iteration limit, and a face that answers NaN.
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
#include <ostream>
#include <string>
#include <tuple>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "problems/solver.h"
#include "solvers/registry.h"
#include "solvers/test/path_examples.h"

namespace bladepath {
namespace testing {
// Test parameters print by name (ctest lists them).
void PrintTo(NanPart part, std::ostream* os) { *os << NanPartName(part); }
}  // namespace testing

namespace {

using testing::ConformanceExample;
using testing::NanPart;
using testing::PathExample;

// Feasibility as the project states it: no waypoint deeper than this inside
// (outside), or farther than this from the boundary (on_surface).
constexpr double kFeasibleTol = 1e-9;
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

// What is asked of a backend.
enum class Role {
  kOptimiser,  // reaches the optimum of every example
  kHeuristic,  // the seed's NN/SA flow: not expected to reach optima
  kBaseline,   // returns the seed's straight initial path (eq. 15)
  // The seed's energy E_l + E_c at fixed temperatures, minimised: a soft
  // penalty, so waypoints may end inside, and the status it reports says
  // only that the minimisation ended (ceres_energy; docs/ceres.md).
  kPenalty,
};

std::optional<Role> RoleOf(const std::string& backend) {
  static const std::map<std::string, Role> kRoles = {
      {"ceres", Role::kOptimiser},      {"ipopt", Role::kOptimiser},
      {"ceres_energy", Role::kPenalty}, {"nn_sa", Role::kHeuristic},
      {"straight", Role::kBaseline},
  };
  const auto it = kRoles.find(backend);
  if (it == kRoles.end()) return std::nullopt;
  return it->second;
}

SolveResult SolveWith(const std::string& backend, const Problem& problem,
                      const std::map<std::string, std::string>& set = {},
                      const std::optional<Path>& init = std::nullopt) {
  const std::unique_ptr<Solver> solver = MakeSolver(backend);
  SolveRequest request = BuildRequest(problem, *solver, set);
  request.initial_path = init;
  return solver->Solve(problem, request);
}

bool OnSurface(const Problem& p) {
  return p.feasibility == Feasibility::kOnSurface;
}

bool Feasible(const Problem& p, const SolveResult& r) {
  return r.metrics.max_penetration <= kFeasibleTol &&
         (!OnSurface(p) || r.metrics.max_surface_gap <= kFeasibleTol);
}

std::string Describe(const SolveResult& r) {
  return std::string("status ") + StatusName(r.status) +
         ", E = " + std::to_string(r.metrics.energy) +
         ", penetration = " + std::to_string(r.metrics.max_penetration) +
         ", surface gap = " + std::to_string(r.metrics.max_surface_gap) +
         ", iterations = " + std::to_string(r.iterations);
}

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

// The seed's method keeps waypoints outside only: it has no on-surface mode
// and solves an on_surface problem as outside. Asserted as it stands, so
// that a fix shows up here.
void ExpectNnSaIgnoresOnSurface(const PathExample& e, const SolveResult& r) {
  if (OnSurface(e.problem) && r.status != SolveStatus::kNumericalError) {
    EXPECT_GT(r.metrics.max_surface_gap, kFeasibleTol)
        << "nn_sa now keeps on_surface paths on the surface: update this "
           "expectation";
  }
}

class SolverConformance
    : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {
 protected:
  void SetUp() override {
    const std::optional<Role> role = RoleOf(backend());
    ASSERT_TRUE(role.has_value())
        << "backend " << backend()
        << " has no role in tests/solver_conformance_test.cc (RoleOf)";
    role_ = *role;
    example_ = ConformanceExample(std::get<1>(GetParam()));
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

// What the paper's flow achieves: it stops converged or at its loop limit,
// outside the part (but where NnSaKnownToEndInside), and near the optimum
// on one smooth face.
void ExpectNnSaOutcome(const PathExample& e, const SolveResult& r) {
  EXPECT_TRUE(r.status == SolveStatus::kConverged ||
              r.status == SolveStatus::kIterationLimit);
  if (NnSaKnownToEndInside(e)) {
    EXPECT_GT(r.metrics.max_penetration, kFeasibleTol)
        << "nn_sa now ends outside: remove it from NnSaKnownToEndInside";
    return;
  }
  EXPECT_LE(r.metrics.max_penetration, kFeasibleTol);
  if (OnOneSmoothFace(e)) {
    EXPECT_EQ(r.status, SolveStatus::kConverged);
    EXPECT_LE(r.metrics.energy, e.optimum_energy * (1 + kNnSaGap));
  }
  ExpectNnSaIgnoresOnSurface(e, r);
}

// A penalty method ends as its minimisation does; a feasible end cannot lie
// below the optimum (ExpectWellFormed), and an infeasible one is no success
// for the shared metrics, whatever status it reports.
void ExpectPenaltyOutcome(const SolveResult& r) {
  EXPECT_TRUE(IsSuccess(r.status) || r.status == SolveStatus::kIterationLimit);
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
        EXPECT_TRUE(warm.status == SolveStatus::kConverged ||
                    warm.status == SolveStatus::kIterationLimit);
        ExpectNnSaIgnoresOnSurface(e, warm);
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
  EXPECT_TRUE(r.status == SolveStatus::kTimeLimit || IsSuccess(r.status));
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
  EXPECT_TRUE(r.status == SolveStatus::kIterationLimit || IsSuccess(r.status));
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

// ------------------------------------------------------------ a NaN face

// Cases a backend is known to miss, asserted as they stand (a fix fails the
// test: delete the entry). Ceres screens several starts and drops those
// whose evaluation fails; with the side's gradient NaN on the wedge only a
// start the long way round survives, and Ceres reports that path converged,
// well above the optimum, instead of the failure it met.
bool KnownToClaimSuccess(const std::string& backend, NanPart part) {
  return backend == "ceres" && part == NanPart::kGradient;
}

class NanFaceConformance : public ::testing::TestWithParam<
                               std::tuple<std::string, NanPart, std::string>> {
};

TEST_P(NanFaceConformance, IsNeverASuccess) {
  const auto& [backend, part, feasibility] = GetParam();
  ASSERT_TRUE(RoleOf(backend).has_value()) << backend;
  const Problem p = testing::NanWedgeCylinder(part, feasibility);
  SolveResult r;
  ASSERT_NO_THROW(r = SolveWith(backend, p));
  SCOPED_TRACE(Describe(r));
  ASSERT_EQ(r.waypoints.rows(), p.num_waypoints);
  // Solver::Solve turns NaN waypoints into numerical_error in any case.
  if (!r.waypoints.allFinite()) {
    EXPECT_EQ(r.status, SolveStatus::kNumericalError);
  }
  if (KnownToClaimSuccess(backend, part)) {
    EXPECT_TRUE(IsSuccess(r.status))
        << "no longer claims success: remove it from KnownToClaimSuccess";
    EXPECT_TRUE(r.waypoints.allFinite());
    EXPECT_LE(r.metrics.max_penetration, kFeasibleTol);
    return;
  }
  EXPECT_FALSE(IsSuccess(r.status));
  if (RoleOf(backend) == Role::kBaseline) {
    // The points outside the wedge still show the line is inside.
    EXPECT_EQ(r.status, SolveStatus::kInfeasible);
  }
}

std::string NanParamName(const ::testing::TestParamInfo<
                         std::tuple<std::string, NanPart, std::string>>& i) {
  return std::get<0>(i.param) + "_" + NanPartName(std::get<1>(i.param)) + "_" +
         std::get<2>(i.param);
}

INSTANTIATE_TEST_SUITE_P(
    Backends, NanFaceConformance,
    ::testing::Combine(::testing::ValuesIn(SolverNames()),
                       ::testing::Values(NanPart::kValue, NanPart::kGradient,
                                         NanPart::kEverything),
                       ::testing::Values("outside", "on_surface")),
    NanParamName);

// --------------------------------------------------- an --init that misfits

// The CLI's LoadInitialPath rejects an --init whose size or ends differ
// from the problem's; through the API each backend meets it itself. It must
// throw InputError naming "init", or return N waypoints from the problem's
// start to its goal.
enum class Misfit { kSize, kEnds };

void PrintTo(Misfit misfit, std::ostream* os) {
  *os << (misfit == Misfit::kSize ? "size" : "ends");
}

// Cases known to miss that, asserted as they stand (a fix fails the test:
// delete the entry). ipopt, nn_sa and straight keep the init's own ends;
// ipopt solves a shorter init as a coarse level between its own ends and
// refines that; nn_sa and straight return it as their path (Solver::Solve
// falls back to the initial path when a backend returns the wrong size).
bool KnownToMisfit(const std::string& backend, Misfit) {
  return backend == "ipopt" || backend == "nn_sa" || backend == "straight";
}

class InitConformance
    : public ::testing::TestWithParam<std::tuple<std::string, Misfit>> {};

TEST_P(InitConformance, MisfitIsRejectedOrMadeToFit) {
  const auto& [backend, misfit] = GetParam();
  ASSERT_TRUE(RoleOf(backend).has_value()) << backend;
  const Problem p = ParseProblem(
      testing::CylinderProblemJson(0.95, 0.3 * M_PI, 1.0, 12, "outside"));
  Path init = StraightLinePath(p);
  if (misfit == Misfit::kSize) {
    init = Path(init.topRows(5));
  } else {
    init(0, 0) += 0.1;
  }
  std::optional<SolveResult> r;
  try {
    r = SolveWith(backend, p, {}, init);
  } catch (const InputError& error) {
    EXPECT_EQ(error.field(), "init") << error.what();
  }
  const bool fits =
      !r || (r->waypoints.rows() == p.num_waypoints &&
             r->waypoints.row(0).transpose() == p.start &&
             r->waypoints.row(p.num_waypoints - 1).transpose() == p.goal);
  if (KnownToMisfit(backend, misfit)) {
    EXPECT_FALSE(fits) << "now rejected or made to fit: remove it from "
                          "KnownToMisfit";
  } else {
    EXPECT_TRUE(fits) << (r ? Describe(*r) : "");
  }
}

INSTANTIATE_TEST_SUITE_P(
    Backends, InitConformance,
    ::testing::Combine(::testing::ValuesIn(SolverNames()),
                       ::testing::Values(Misfit::kSize, Misfit::kEnds)),
    [](const ::testing::TestParamInfo<std::tuple<std::string, Misfit>>& i) {
      return std::get<0>(i.param) +
             (std::get<1>(i.param) == Misfit::kSize ? "_size" : "_ends");
    });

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

// The NaN face answers NaN inside its wedge only, and as its base face
// elsewhere.
TEST(ConformanceSuite, NanWedgeFaceIsNanOnlyInItsWedge) {
  const Problem p = testing::NanWedgeCylinder(NanPart::kEverything, "outside");
  const Problem plain = ParseProblem(
      testing::CylinderProblemJson(0.95, 0.8 * M_PI, 1.5, 15, "outside"));
  const Vec3 in_wedge(0.1, 0.5, 1.0), elsewhere(0.5, -0.1, 1.0);
  int side = -1;
  for (int m = 0; m < p.solid->num_faces(); ++m) {
    if (p.solid->face(m).name() == "side") side = m;
  }
  ASSERT_GE(side, 0);
  const Face& f = p.solid->face(side);
  EXPECT_TRUE(std::isnan(f.Value(in_wedge)));
  EXPECT_FALSE(f.Gradient(in_wedge).allFinite());
  Vec3 q;
  EXPECT_TRUE(f.NearestSurfacePoint(in_wedge, &q));
  EXPECT_FALSE(q.allFinite());
  EXPECT_EQ(f.Value(elsewhere), plain.solid->face(side).Value(elsewhere));
  EXPECT_TRUE(p.solid->Inside(elsewhere));
  const Problem value_only =
      testing::NanWedgeCylinder(NanPart::kValue, "outside");
  EXPECT_TRUE(value_only.solid->face(side).Gradient(in_wedge).allFinite());
}

}  // namespace
}  // namespace bladepath
