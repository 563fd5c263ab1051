// The incumbent's polish (problems/certify/polish.h): what it returns is
// feasible, no worse than its input, never below a proven bound, and on a
// cylinder the closed-form optimum.
#include <gtest/gtest.h>

#include <random>

#include "problems/certify/branch_bound.h"
#include "problems/certify/certificate.h"
#include "problems/certify/polish.h"
#include "problems/metrics.h"
#include "tests/problems/certify/certify_sweep.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;

// Feasible to the branch and bound's 1e-9 m, judged by the shared metrics.
void ExpectFeasible(const Problem& p, const Path& path) {
  ASSERT_EQ(path.rows(), p.num_waypoints);
  EXPECT_EQ(path.row(0), p.start.transpose());
  EXPECT_EQ(path.row(p.num_waypoints - 1), p.goal.transpose());
  const Metrics m = ComputeMetrics(*p.solid, path);
  EXPECT_LE(m.max_penetration, 1e-9) << p.name;
  if (p.feasibility == Feasibility::kOnSurface) {
    EXPECT_LE(m.max_surface_gap, 1e-9) << p.name;
  }
}

TEST(CertifyPolish, CylinderStraightLineReachesTheClosedForm) {
  for (const char* mode : {"outside", "on_surface"}) {
    for (int n : {6, 22}) {
      const double dtheta = 0.6 * M_PI;
      const Problem p =
          ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, n, mode));
      Path start;
      double e0;
      ASSERT_TRUE(MakeFeasible(p, StraightLinePath(p), &start, &e0));
      Path polished;
      double e;
      ASSERT_TRUE(PolishPath(p, start, e0, &polished, &e)) << mode << n;
      ExpectFeasible(p, polished);
      EXPECT_DOUBLE_EQ(e, PathEnergy(polished));
      const double opt = CylinderOptimalEnergy(0.95, dtheta, 2.0, n);
      // A polished path below the optimum would be infeasible.
      EXPECT_GE(e, opt * (1.0 - 1e-12)) << mode << " " << n;
      EXPECT_LE(e, opt * (1.0 + 1e-9)) << mode << " " << n;
    }
  }
}

// Random feasible paths about random cones and cambered segments,
// polished: feasible, not above their own energy, and never below the
// branch and bound's proven bound.
TEST(CertifyPolish, RandomPathsStayFeasibleAndAboveTheBound) {
  std::mt19937 rng(23);
  int improved = 0;
  for (int k = 0; k < 12; ++k) {
    const Problem p = sweep::RandomProblem(&rng, k);
    BranchBoundOptions options;
    options.tol = 1e-4;
    options.max_time_s = 1.0;
    const CertifyResult r = Certify(p, options);
    ASSERT_TRUE(std::isfinite(r.lower_bound)) << p.name;
    for (const Path& path : sweep::FeasiblePaths(p, r.best_path, &rng, 4)) {
      const double e0 = PathEnergy(path);
      Path polished;
      double e;
      if (!PolishPath(p, path, e0, &polished, &e)) continue;
      ++improved;
      ExpectFeasible(p, polished);
      EXPECT_LT(e, e0) << p.name;
      EXPECT_LE(r.lower_bound, e + sweep::Slack(p, polished)) << p.name;
    }
  }
  // Random paths moved onto the solid are far from stationary.
  EXPECT_GE(improved, 12);
}

}  // namespace
}  // namespace bladepath::certify
