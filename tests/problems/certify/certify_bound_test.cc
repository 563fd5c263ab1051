// Validity of the certified lower bound (problems/certify): never above a
// feasible path's energy, equal to the closed form on cylinders.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/metrics.h"
#include "tests/problems/certify/certify_sweep.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;
using bladepath::testing::LoadPart;
using bladepath::testing::SolveWith;
using sweep::ExpectValid;
using sweep::Slack;
using sweep::Sweep;

TEST(CertifyBound, CylindersEqualTheClosedForm) {
  for (double dtheta : {0.2, 0.5 * M_PI, 0.75 * M_PI, 0.9 * M_PI}) {
    for (int n : {6, 22}) {
      const Problem p = ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, n));
      BranchBoundOptions options;
      // Certified at 1e-10; the bound itself is held to 1e-10 of the
      // closed form at a tighter tolerance.
      options.tol = 1e-10;
      EXPECT_EQ(Certify(p, options).status, CertifyStatus::kCertified)
          << "dtheta " << dtheta << " N " << n;
      options.tol = 1e-12;
      const CertifyResult r = Certify(p, options);
      const double e = CylinderOptimalEnergy(0.95, dtheta, 2.0, n);
      EXPECT_LE(r.lower_bound, e) << dtheta << " " << n;
      EXPECT_NEAR(r.lower_bound, e, 1e-10 * e) << dtheta << " " << n;
    }
  }
}

TEST(CertifyBound, DefaultPartsBelowEverySolver) {
  std::mt19937 rng(7);
  for (const char* part : {"root", "middle", "tip"}) {
    for (const char* mode : {"outside", "on_surface"}) {
      const Problem p = LoadPart(part, mode);
      const CertifyResult r = ExpectValid(p, 1e-6, &rng, 20);
      if (std::string(mode) == "outside") {
        EXPECT_EQ(r.status, CertifyStatus::kCertified) << part << r.reason;
        EXPECT_EQ(r.stop, SearchStop::kNone) << part;  // the queue closed
      }
      for (const char* solver : {"ipopt", "ceres"}) {
        const SolveResult s = SolveWith(solver, p);
        if (!IsSuccess(s.status)) continue;
        EXPECT_LE(r.lower_bound, s.metrics.energy + Slack(p, s.waypoints))
            << part << " " << mode << " " << solver;
      }
    }
  }
}

TEST(CertifyBound, RandomProblemsNeverAboveAFeasiblePath) {
  Sweep(240, 11, 1e-4, 20);
}

}  // namespace
}  // namespace bladepath::certify
