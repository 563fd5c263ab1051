// The polar bound (problems/certify/polar.h): it meets the closed-form
// optimum of cylinder wraps of every angle, pi included; no path outside
// the cylinder is below it, however often it winds; the branch and bound
// closes the wraps of pi with it, and --check verifies its leaves and
// rejects them tampered.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/certify/polar.h"
#include "problems/metrics.h"
#include "tests/problems/certify/certify_test_util.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;
using bladepath::testing::SourcePath;
using test::Quadrics;

TEST(CertifyPolar, FindsOnlyCircularCylinders) {
  const QuadricPath cyl =
      Quadrics(ParseProblem(CylinderProblemJson(0.95, 1.0, 2.0, 6)));
  ASSERT_EQ(CircularCylinderFace(cyl), 0);  // the side; the caps are planes
  EXPECT_EQ(PolarBound(cyl, 1), -std::numeric_limits<double>::infinity());
  QuadricPath off = cyl;
  off.faces[0].A(1, 1) *= 1.01;  // elliptic
  EXPECT_EQ(CircularCylinderFace(off), -1);
  off = cyl;
  off.faces[0].b.x() = 1e-3;  // off the z axis
  EXPECT_EQ(CircularCylinderFace(off), -1);
  const QuadricPath cone =
      Quadrics(LoadProblem(SourcePath("problems/tip.json")));
  EXPECT_EQ(CircularCylinderFace(cone), -1);
}

// On the surface at even angles and heights every term of the bound is
// attained: it is the discrete optimum, whichever way is shorter, and at
// pi both are, wherever a step turns by at most about 0.26 pi (beyond,
// the dual of 1 - cos, concave past pi / 2, has a gap of its own).
TEST(CertifyPolar, MeetsTheClosedFormOfEveryWrap) {
  for (const double radius : {0.3, 0.95, 1.5}) {
    for (const double turns : {0.3, 0.9, 1.0, 1.2, 1.9, -0.7}) {
      for (const double dz : {0.0, 2.0}) {
        for (const int n : {4, 22, 200}) {
          const double dtheta = turns * M_PI;
          const QuadricPath qp = Quadrics(
              ParseProblem(CylinderProblemJson(radius, dtheta, dz, n)));
          const double closed = CylinderOptimalEnergy(
              radius, std::remainder(dtheta, 2 * M_PI), dz, n);
          const double bound = PolarBound(qp, 0);
          EXPECT_LE(bound, closed * (1 + 1e-15))
              << radius << " " << turns << " " << dz << " " << n;
          const double step =
              std::abs(std::remainder(dtheta, 2 * M_PI)) / (n - 1);
          if (step <= 0.25 * M_PI) {
            EXPECT_GE(bound, closed * (1 - 1e-12))
                << radius << " " << turns << " " << dz << " " << n;
          } else {
            EXPECT_GT(bound, 0.5 * closed);
          }
          // The path it describes the short way round is that optimum.
          const bool positive = std::remainder(dtheta, 2 * M_PI) >= 0.0;
          EXPECT_NEAR(PathEnergy(PolarPath(qp, 0, positive)), closed,
                      1e-13 * closed);
        }
      }
    }
  }
}

// Paths whose free waypoints are outside the cylinder at any height and
// radius, turning by up to 0.99 pi a step either way (winding several
// times), and the optimum's neighbours: none is below the bound.
TEST(CertifyPolar, NoPathOutsideIsBelowIt) {
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int near_optimum = 0;
  for (int k = 0; k < 1000; ++k) {
    const double radius = 0.2 + 1.5 * u(rng);
    const int n = 3 + static_cast<int>(20 * u(rng));
    const Problem p = ParseProblem(CylinderProblemJson(
        radius, 2 * M_PI * (u(rng) - 0.5), 3.0 * u(rng), n));
    QuadricPath qp = Quadrics(p);
    // Ends off the surface too.
    if (k % 2) qp.start.head<2>() *= 1.0 + u(rng);
    const double bound = PolarBound(qp, 0);
    ASSERT_TRUE(std::isfinite(bound));
    Path path = PolarPath(qp, 0, u(rng) < 0.5);
    double phi = std::atan2(qp.start.y(), qp.start.x());
    for (int i = 1; i + 1 < n; ++i) {
      double r, z;
      if (k % 4 == 0) {
        // Near the optimum of either way round: radius a hair outside.
        r = radius * (1 + 1e-12 + 1e-6 * u(rng));
        const Vec3 q = path.row(i).transpose();
        phi = std::atan2(q.y(), q.x()) + 1e-6 * (u(rng) - 0.5);
        z = q.z() + 1e-6 * (u(rng) - 0.5);
      } else {
        r = radius * (1 + 1e-12 + 2.0 * u(rng) * u(rng));
        phi += 0.99 * M_PI * (2 * u(rng) - 1);
        z = qp.start.z() + 6.0 * (u(rng) - 0.5);
      }
      path.row(i) << r * std::cos(phi), r * std::sin(phi), z;
    }
    near_optimum += k % 4 == 0;
    EXPECT_GE(PathEnergy(path), bound) << "problem " << k;
  }
  EXPECT_EQ(near_optimum, 250);
}

CertifyResult CertifyWrapOfPi(int n, const std::string& mode, double tol) {
  BranchBoundOptions options;
  options.tol = tol;
  options.max_time_s = 20.0;
  return Certify(ParseProblem(CylinderProblemJson(0.95, M_PI, 2.0, n, mode)),
                 options);
}

int PolarLeaves(const nlohmann::json& c) {
  int count = 0;
  for (const nlohmann::json& leaf : c["leaves"]) {
    count += leaf.value("kind", "") == "polar";
  }
  return count;
}

// Both ways round are optimal, and the dual of the face rows has a gap
// there (certify_spatial_test.cc); the polar leaves close it.
TEST(CertifyPolar, ClosesTheWrapsOfPi) {
  for (const std::string mode : {"outside", "on_surface"}) {
    for (const int n : {6, 22}) {
      const double closed = CylinderOptimalEnergy(0.95, M_PI, 2.0, n);
      const CertifyResult r = CertifyWrapOfPi(n, mode, 1e-10);
      EXPECT_EQ(r.status, CertifyStatus::kCertified) << mode << n << r.reason;
      EXPECT_EQ(r.spatial_splits, 0) << mode << n;
      EXPECT_LE(r.lower_bound, closed) << mode << n;
      EXPECT_NEAR(r.lower_bound, closed, 1e-10 * closed) << mode << n;
      EXPECT_NEAR(r.upper_bound, closed, 1e-13 * closed) << mode << n;
      EXPECT_GT(PolarLeaves(r.certificate), 0) << mode << n;
      EXPECT_EQ(PolarLeaves(r.certificate), r.polar_leaves) << mode << n;
      const CheckResult k = CheckCertificate(r.certificate);
      EXPECT_TRUE(k.valid) << mode << n << k.reason;
      EXPECT_EQ(k.lower_bound, r.lower_bound);
    }
  }
}

// Under pi at large N no waypoint's ball reaches a cap: the root is a
// polar leaf, no dual solve (certify_chain_test.cc has the chains).
TEST(CertifyPolar, ClosesALargeCylinderAtItsRoot) {
  const double e = CylinderOptimalEnergy(0.95, 0.75 * M_PI, 2.0, 600);
  for (const std::string mode : {"outside", "on_surface"}) {
    BranchBoundOptions options;
    options.tol = 1e-12;
    const CertifyResult r = Certify(
        ParseProblem(CylinderProblemJson(0.95, 0.75 * M_PI, 2.0, 600, mode)),
        options);
    ASSERT_EQ(r.status, CertifyStatus::kCertified) << mode << r.reason;
    EXPECT_EQ(r.nodes, 1) << mode;
    EXPECT_EQ(r.polar_leaves, 1) << mode;
    EXPECT_EQ(r.newton_steps, 0) << mode;
    EXPECT_LE(r.lower_bound, e) << mode;
    EXPECT_NEAR(r.lower_bound, e, 1e-11 * e) << mode;
    const CheckResult k = CheckCertificate(r.certificate);
    EXPECT_TRUE(k.valid) << mode << k.reason;
  }
}

TEST(CertifyPolar, CheckRejectsTamperedPolarLeaves) {
  const CertifyResult r = CertifyWrapOfPi(22, "outside", 1e-6);
  ASSERT_EQ(r.status, CertifyStatus::kCertified) << r.reason;
  const nlohmann::json& c = r.certificate;
  ASSERT_TRUE(CheckCertificate(c).valid);
  int tampered = 0;
  for (size_t l = 0; l < c["leaves"].size(); ++l) {
    if (c["leaves"][l].value("kind", "") != "polar") continue;
    nlohmann::json bad = c;
    // Above what the bound proves: the optimum, the upper bound here.
    bad["leaves"][l]["bound"] = r.upper_bound * (1 + 1e-9);
    const CheckResult k = CheckCertificate(bad);
    EXPECT_FALSE(k.valid) << "bound of leaf " << l;
    EXPECT_NE(k.reason.find("polar bound is below"), std::string::npos)
        << k.reason;
    bad = c;
    bad["leaves"][l]["face"] = 1;  // a cap
    EXPECT_FALSE(CheckCertificate(bad).valid) << "face of leaf " << l;
    bad = c;
    bad["leaves"].erase(l);
    EXPECT_FALSE(CheckCertificate(bad).valid) << "leaf " << l << " dropped";
    ++tampered;
  }
  EXPECT_GT(tampered, 0);
  // A thinner cylinder in the problem: its polar bound is below the
  // recorded ones.
  nlohmann::json bad = c;
  bad["problem"]["solid"]["radius"] = 0.9;
  EXPECT_FALSE(CheckCertificate(bad).valid);
}

}  // namespace
}  // namespace bladepath::certify
