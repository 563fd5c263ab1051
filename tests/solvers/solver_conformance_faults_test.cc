// Conformance of every registered backend on input it should not be able
// to trust (after Drake's solvers/test/): a face that answers NaN on a wedge
// the path must cross, and an --init that misfits the problem. Each backend
// must fail cleanly or make the input fit; known misses are asserted as
// they stand, so that a fix shows up here.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <ostream>
#include <string>
#include <tuple>

#include "problems/problem.h"
#include "problems/solver.h"
#include "solvers/registry.h"
#include "solvers/test/conformance.h"
#include "solvers/test/path_examples.h"

namespace bladepath {
namespace testing {
// Test parameters print by name (ctest lists them).
void PrintTo(NanPart part, std::ostream* os) { *os << NanPartName(part); }
}  // namespace testing

namespace {

using testing::Describe;
using testing::kFeasibleTol;
using testing::NanPart;
using testing::Role;
using testing::RoleOf;
using testing::SolveWith;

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
  if (testing::Refuses(*MakeSolver(backend), p)) {
    EXPECT_THROW(SolveWith(backend, p), InputError);  // before any NaN
    return;
  }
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
// delete the entry). nn_sa and straight keep the init's own ends and return
// it as their path (Solver::Solve falls back to the initial path when a
// backend returns the wrong size).
bool KnownToMisfit(const std::string& backend, Misfit) {
  return backend == "nn_sa" || backend == "straight";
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
