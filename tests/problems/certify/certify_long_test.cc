// The long sweeps (label `long`): 1000 random problems at tol 1e-6, each
// also solved by Ipopt and Ceres, and cylinder wraps about pi (both ways
// round nearly or exactly equal) against their closed form;
// BLADEPATH_LONG_SAMPLE bounds how many.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "problems/metrics.h"
#include "tests/problems/certify/certify_sweep.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

TEST(CertifyLong, ThousandRandomProblems) {
  sweep::Sweep(testing::LongSample(1000), 12345, 1e-6, 1);
}

// Wraps of 0.9 pi to 1.2 pi (beyond pi the optimum goes the other way),
// one in four exactly pi, outside and on_surface. Outside, the closed form
// is the optimum, so no bound may exceed it.
TEST(CertifyLong, WrapsAboutPi) {
  std::mt19937 rng(2718);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int count = testing::LongSample(100);
  int certified = 0;
  for (int k = 0; k < count; ++k) {
    const double dtheta = k % 4 == 0 ? M_PI : M_PI * (0.9 + 0.3 * u(rng));
    const double radius = 0.3 + 1.2 * u(rng);
    const double dz = 0.5 + 2.0 * u(rng);
    const int n = 4 + static_cast<int>(9 * u(rng));
    const char* mode = k % 2 ? "on_surface" : "outside";
    Problem p =
        ParseProblem(testing::CylinderProblemJson(radius, dtheta, dz, n, mode));
    p.name = "wrap-" + std::to_string(k);
    const CertifyResult r = sweep::ExpectValid(p, 1e-6, &rng, 6, 2.0);
    certified += r.status == CertifyStatus::kCertified;
    double closed;
    if (p.feasibility == Feasibility::kOutside &&
        ClosedFormOptimalEnergy(p, &closed)) {
      EXPECT_LE(r.lower_bound, closed * (1.0 + 1e-12)) << p.name;
    }
  }
  ::testing::Test::RecordProperty("certified", certified);
  std::printf("wraps about pi: certified %d of %d at tol 1e-6\n", certified,
              count);
  // The polar bound (polar.h) closes every one, in milliseconds against
  // the 2 s limit.
  EXPECT_EQ(certified, count);
}

}  // namespace
}  // namespace bladepath::certify
