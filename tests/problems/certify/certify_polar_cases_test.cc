// The polar bound by cases (problems/certify/polar_cases.h): no path whose
// waypoints dip inside the radius beyond a cap is below it, with or
// without an assignment; it is the polar bound where no ball reaches a
// cap; the branch and bound closes large wraps of pi, whose balls reach
// the caps, at the root.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/certify/polar_cases.h"
#include "problems/metrics.h"
#include "tests/problems/certify/certify_test_util.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;
using test::Quadrics;

// A cylinder of radius r from z = 0 to z_max, the ends at height 0.5 and
// 0.5 + dz, turned by dtheta.
nlohmann::json CappedCylinderJson(double r, double z_max, double dtheta,
                                  double dz, int n) {
  nlohmann::json j = CylinderProblemJson(r, dtheta, dz, n);
  j["solid"]["z_max"] = z_max;
  return j;
}

double FaceValue(const QuadricCoefficients& q, const Vec3& p) {
  return p.dot(q.A * p) + q.b.dot(p) + q.c;
}

// Paths over the top cap (across the chord, some waypoints at radius >= R
// on the way) or mixing waypoints outside the radius with ones beyond
// either cap; on_surface, the same on the side and the caps. Each waypoint
// is assigned to a face it is outside of (on). None is below the bound, for
// its assignment or none; enough are below the polar bound without cases
// that the cases are what holds them.
TEST(CertifyPolarCases, NoPathPastACapIsBelowIt) {
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const bool on : {false, true}) {
    int below_polar = 0;
    // Outside, a hair beyond each face and any distance further; on_surface
    // on it.
    const double hair = on ? 0.0 : 1e-12, far = on ? 0.0 : 1.0;
    for (int k = 0; k < 1000; ++k) {
      const double radius = 0.2 + 1.5 * u(rng);
      const double z_max = 0.5 + 0.01 + u(rng) * u(rng);
      const double dtheta = 2 * M_PI * (u(rng) - 0.5);
      const double dz = std::min(z_max - 0.5, 0.5) * (2 * u(rng) - 1);
      const int n = 3 + static_cast<int>(40 * u(rng));
      nlohmann::json j = CappedCylinderJson(radius, z_max, dtheta, dz, n);
      if (on) j["feasibility"] = "on_surface";
      const QuadricPath qp = Quadrics(ParseProblem(j));
      Path path(n, 3);
      path.row(0) = qp.start.transpose();
      path.row(n - 1) = qp.goal.transpose();
      double phi = 0.0;
      for (int i = 1; i + 1 < n; ++i) {
        const double t = static_cast<double>(i) / (n - 1);
        Vec3 p;
        if (k % 2 == 0) {  // over the top, inside the radius on the chord
          p = (1 - t) * qp.start + t * qp.goal;
          p.head<2>() *= 1.0 - 0.05 * u(rng) + far * 0.1 * u(rng);
          p.z() = z_max * (1 + hair) + far * 0.05 * u(rng) * u(rng);
        } else if (u(rng) < 0.5) {  // the side
          phi += 0.99 * M_PI * (2 * u(rng) - 1);
          const double r = radius * (1 + hair + far * u(rng) * u(rng));
          const double z = on ? z_max * u(rng) : 3.0 * (u(rng) - 0.5);
          p << r * std::cos(phi), r * std::sin(phi), z;
        } else {  // either cap
          phi += 0.99 * M_PI * (2 * u(rng) - 1);
          const double r = radius * u(rng);
          const double z = u(rng) < 0.5
                               ? z_max * (1 + hair) + far * 0.1 * u(rng)
                               : -hair - far * 0.1 * u(rng);
          p << r * std::cos(phi), r * std::sin(phi), z;
        }
        path.row(i) = p.transpose();
      }
      Assignment sigma(qp.num_free, -1);
      for (int i = 0; i < qp.num_free; ++i) {
        const Vec3 p = path.row(i + 1).transpose();
        double least = on ? 1e-12 : 0.0;  // |F| on_surface, F outside
        for (int f = 0; f < static_cast<int>(qp.faces.size()); ++f) {
          const double v = FaceValue(qp.faces[f], p);
          if (on ? std::abs(v) <= least : v < least) {
            sigma[i] = f;
            if (on) least = std::abs(v);
          }
        }
        ASSERT_GE(sigma[i], 0) << on << " problem " << k << " waypoint " << i;
      }
      const double e = PathEnergy(path);
      PolarCases cases(qp, 0);
      EXPECT_GE(e, cases.Bound(Assignment(qp.num_free, -1), e))
          << on << " problem " << k;
      EXPECT_GE(e, cases.Bound(sigma, e)) << on << " problem " << k;
      // At a higher energy the balls are larger: still a bound on min(E, .).
      EXPECT_GE(e, cases.Bound(sigma, 4 * e)) << on << " problem " << k;
      below_polar += e < PolarBound(qp, 0);
    }
    EXPECT_GE(below_polar, 50) << on;  // 102 and 136 of the 1000
  }
}

// Far from the caps nothing is open: the bound is the polar bound, which
// meets the closed form (certify_polar_test.cc); a cap within reach of
// the balls lowers it.
TEST(CertifyPolarCases, IsThePolarBoundWhereNoBallReachesACap) {
  for (const int n : {6, 22}) {
    const QuadricPath qp =
        Quadrics(ParseProblem(CylinderProblemJson(0.95, 0.75 * M_PI, 0.5, n)));
    const double polar = PolarBound(qp, 0);
    PolarCases cases(qp, 0);
    EXPECT_EQ(cases.Bound(Assignment(qp.num_free, -1), polar), polar) << n;
    EXPECT_EQ(UncoveredWaypoint(qp, Assignment(qp.num_free, -1), 0, polar), -1)
        << n;
    const QuadricPath near = Quadrics(
        ParseProblem(CappedCylinderJson(0.95, 0.55, 0.75 * M_PI, 0.0, n)));
    PolarCases near_cases(near, 0);
    const double lowered =
        near_cases.Bound(Assignment(near.num_free, -1), polar);
    EXPECT_LT(lowered, PolarBound(near, 0)) << n;
    EXPECT_GT(lowered, 0.0) << n;
  }
}

// A wrap of pi at N = 1000 or 200: the waypoints' balls at the optimum's
// energy reach the caps, one unit away; the cases still close the root.
TEST(CertifyPolarCases, ClosesLargeWrapsOfPiAtTheRoot) {
  for (const std::string mode : {"outside", "on_surface"}) {
    for (const int n : {200, 1000}) {
      const double e = CylinderOptimalEnergy(0.95, M_PI, 2.0, n);
      const Problem p =
          ParseProblem(CylinderProblemJson(0.95, M_PI, 2.0, n, mode));
      const QuadricPath qp = Quadrics(p);
      ASSERT_GE(UncoveredWaypoint(qp, Assignment(qp.num_free, -1), 0, e), 0)
          << mode << n << ": no ball reaches a cap";
      BranchBoundOptions options;
      options.tol = 1e-10;
      options.max_time_s = 20.0;
      const CertifyResult r = Certify(p, options);
      ASSERT_EQ(r.status, CertifyStatus::kCertified) << mode << n << r.reason;
      EXPECT_EQ(r.nodes, 1) << mode << n;
      EXPECT_EQ(r.polar_leaves, 1) << mode << n;
      EXPECT_LE(r.lower_bound, e) << mode << n;
      EXPECT_NEAR(r.lower_bound, e, 1e-10 * e) << mode << n;
      const CheckResult k = CheckCertificate(r.certificate);
      EXPECT_TRUE(k.valid) << mode << n << k.reason;
      EXPECT_EQ(k.lower_bound, r.lower_bound) << mode << n;
    }
  }
}

}  // namespace
}  // namespace bladepath::certify
