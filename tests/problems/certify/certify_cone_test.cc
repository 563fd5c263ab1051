// Thin elliptic cones of the cross-check (scripts/cross_check.py 20 SEED)
// whose paths go round the thin section's edge, where spatial branching
// does the work: certified within 1e-6 under a Newton-step budget (a count,
// so the test does not depend on the machine), their certificates check,
// and no feasible path (near the optimum, random, or Ipopt's) is below the
// bound.
#include <gtest/gtest.h>

#include <random>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "tests/problems/certify/certify_sweep.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

struct ConeCase {
  const char* name;
  const char* json;
};

// Written by scripts/cross_check.py 20 3 and 20 1 (their cone17 and cone5).
const ConeCase kCones[] = {
    {"s3-cone17-on_surface",
     R"({"name": "cone17-on_surface", "solid": {"type": "elliptic_cone",
      "semi_axis_a": 0.5547685625379698, "semi_axis_b": 0.12816766529922768,
      "apex_z": 5.476615901107817, "z_min": 0.0, "z_max": 3.5},
      "start": [0.35139501243030014, -0.0790079331294385, 0.6360593552717828],
      "goal": [-0.027226474050231486, 0.07124272472769069, 2.420565562711825],
      "waypoints": 10, "feasibility": "on_surface"})"},
    {"s1-cone5-outside",
     R"({"name": "cone5-outside", "solid": {"type": "elliptic_cone",
      "semi_axis_a": 0.38462297186406447, "semi_axis_b": 0.1331737963400323,
      "apex_z": 6.885937630333073, "z_min": 0.0, "z_max": 3.5},
      "start": [0.30298613694395765, -0.05587773766809079, 0.7400725927257517],
      "goal": [-0.09832884392822613, 0.06017523029432408, 3.3110168215192433],
      "waypoints": 18, "feasibility": "outside"})"},
};

TEST(CertifyCone, ThinConesCertifyWithSpatialSplits) {
  std::mt19937 rng(26);
  for (const ConeCase& c : kCones) {
    const Problem p = ParseProblem(nlohmann::json::parse(c.json));
    BranchBoundOptions options;
    options.tol = 1e-6;
    options.max_time_s = 120.0;  // the step budget below is the limit
    options.max_newton_steps = 60000;
    const CertifyResult r = Certify(p, options);
    ASSERT_EQ(r.status, CertifyStatus::kCertified) << c.name << " " << r.reason;
    EXPECT_GT(r.spatial_splits, 0) << c.name;
    EXPECT_LE((r.upper_bound - r.lower_bound) / r.upper_bound, 1e-6);
    const CheckResult k = CheckCertificate(r.certificate);
    ASSERT_TRUE(k.valid) << c.name << " " << k.reason;
    EXPECT_EQ(k.lower_bound, r.lower_bound) << c.name;
    for (const Path& path : sweep::FeasiblePaths(p, r.best_path, &rng, 16)) {
      EXPECT_LE(r.lower_bound, PathEnergy(path) + sweep::Slack(p, path))
          << c.name;
    }
    const SolveResult s = testing::SolveWith("ipopt", p);
    const Metrics m = ComputeMetrics(*p.solid, s.waypoints);
    if (m.max_penetration <= 1e-9 &&
        (p.feasibility == Feasibility::kOutside || m.max_surface_gap <= 1e-9)) {
      EXPECT_LE(r.lower_bound, m.energy + sweep::Slack(p, s.waypoints))
          << c.name;
    }
  }
}

}  // namespace
}  // namespace bladepath::certify
