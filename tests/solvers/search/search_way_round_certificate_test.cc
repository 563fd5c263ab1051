// The certificate that settles which way round the part the path goes
// without a local solve (solvers/search/way_round.h), against helices on a
// cylinder whose energies are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/search/way_round.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

constexpr double kRadius = 0.95;
constexpr double kRise = 2.0;
constexpr int kWaypoints = 22;

// The discrete optimum round the cylinder through angle `turn` (negative:
// the other way): waypoints evenly spaced on the helix.
Path Helix(double turn) {
  Path path(kWaypoints, 3);
  for (int i = 0; i < kWaypoints; ++i) {
    const double t = static_cast<double>(i) / (kWaypoints - 1);
    path.row(i) << kRadius * std::cos(t * turn), kRadius * std::sin(t * turn),
        0.5 + t * kRise;
  }
  return path;
}

class Certificate : public ::testing::TestWithParam<double> {};
class CertificateSoundness : public ::testing::TestWithParam<double> {};

// Below the energy of the way round the other side, no path round that
// side is within the bound: the certificate holds (on this cylinder up to a
// turn of 0.95 pi; nearer half a turn the two ways round differ too little
// for its bound, docs/cut_search.md §3).
TEST_P(Certificate, HoldsBelowTheOtherWayRound) {
  const double turn = GetParam() * M_PI;
  const Problem problem = ParseProblem(
      testing::CylinderProblemJson(kRadius, turn, kRise, kWaypoints));
  const Path short_way = Helix(turn);
  const double e_short = PathEnergy(short_way);
  ASSERT_NEAR(e_short, CylinderOptimalEnergy(kRadius, turn, kRise, kWaypoints),
              1e-12 * e_short);
  EXPECT_FALSE(search::OtherSideWithin(problem, short_way, e_short));
}

// At the energy of the long way round, that path itself is within the
// bound: a certificate that still held would be wrong.
TEST_P(CertificateSoundness, FailsOnceTheOtherWayRoundIsWithinTheBound) {
  const double turn = GetParam() * M_PI;
  const Problem problem = ParseProblem(
      testing::CylinderProblemJson(kRadius, turn, kRise, kWaypoints));
  const double e_long = PathEnergy(Helix(turn - 2.0 * M_PI));
  EXPECT_TRUE(
      search::OtherSideWithin(problem, Helix(turn), e_long * (1.0 + 1e-9)));
}

INSTANTIATE_TEST_SUITE_P(Turns, Certificate,
                         ::testing::Values(0.5, 0.75, 0.9, 0.93, 0.95));
INSTANTIATE_TEST_SUITE_P(Turns, CertificateSoundness,
                         ::testing::Values(0.25, 0.5, 0.75, 0.9, 0.99));

// On the root part (a turn of 0.75 pi) the certificate settles the way
// round and the path nowhere cuts through the solid, so its basin is clear:
// the discrete program does not run, Ceres stops at its projected start,
// and the optimum is the closed form's.
class RootWayRound : public ::testing::TestWithParam<std::string> {};

TEST_P(RootWayRound, BasinIsClear) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/root.json"));
  const SolveResult r = testing::SolveWith(GetParam(), problem);
  double closed_form = 0.0;
  ASSERT_TRUE(ClosedFormOptimalEnergy(problem, &closed_form));
  EXPECT_EQ(r.details.at("discrete_start").at("samples"), 0);  // not run
  if (GetParam() == "ceres") {
    EXPECT_EQ(r.details.at("init"), "projected");
  }
  EXPECT_NEAR(r.metrics.energy, closed_form, 1e-9 * closed_form);
}

INSTANTIATE_TEST_SUITE_P(Backends, RootWayRound,
                         ::testing::Values("ipopt", "ceres"));

}  // namespace
}  // namespace bladepath
