// Spatial branching (problems/certify/spatial.h): a cylinder wrap of pi,
// whose single face assignment has a duality gap, is certified with the
// closed-form optimum as its bound without the polar bound; its certificate
// checks, and tampering with its splits, cuts or their multipliers is caught.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/certify/spatial.h"
#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;

// Both ways round are optimal: the relaxation averages them.
Problem WrapOfPi(int n, const std::string& mode = "outside") {
  return ParseProblem(CylinderProblemJson(0.95, M_PI, 2.0, n, mode));
}

// Without the polar bound (certify_polar_test.cc), which closes it with
// no spatial split.
CertifyResult CertifyWrap(double tol) {
  BranchBoundOptions options;
  options.tol = tol;
  options.max_time_s = 20.0;
  options.polar = false;
  return Certify(WrapOfPi(6), options);
}

TEST(CertifySpatial, CutQuadricIsExactOnTheGrid) {
  Vec3 a;
  ASSERT_TRUE(GridDirection(Vec3(0.3, -0.7, 0.2), &a));
  double lo = -1.234567891, hi = 2.345678912, at = 0.1;
  ASSERT_TRUE(GridInterval(&lo, &hi, &at));
  EXPECT_LE(lo, -1.234567891);
  EXPECT_GE(hi, 2.345678912);
  QuadricCoefficients q;
  ASSERT_TRUE(CutQuadric(Cut{0, a, lo, at}, &q));
  // (a.p - lo)(a.p - at) at p = a * s / |a|^2 is (s - lo)(s - at).
  const double s = 0.5 * (lo + at);
  const Vec3 p = a * (s / a.squaredNorm());
  const double value = p.dot(q.A * p) + q.b.dot(p) + q.c;
  EXPECT_NEAR(value, (s - lo) * (s - at), 1e-12);
  // Ends off the grid are refused: their products round.
  EXPECT_FALSE(
      CutQuadric(Cut{0, Vec3(0.1, 0.2, 0.3), 0.1234567890123, 0.9876543}, &q));
}

// Beyond pi the optimum goes the short way round, which the closed form
// (ClosedFormOptimalEnergy) takes; no spatial split is needed there.
TEST(CertifySpatial, WrapsBeyondPiMeetTheClosedForm) {
  for (const double dtheta : {1.2 * M_PI, 1.6 * M_PI}) {
    for (const int n : {6, 22}) {
      const Problem p = ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, n));
      double closed;
      ASSERT_TRUE(ClosedFormOptimalEnergy(p, &closed));
      BranchBoundOptions options;
      options.tol = 1e-10;
      const CertifyResult r = Certify(p, options);
      EXPECT_EQ(r.status, CertifyStatus::kCertified) << dtheta << " " << n;
      EXPECT_LE(r.lower_bound, closed);
      EXPECT_NEAR(r.lower_bound, closed, 1e-10 * closed) << dtheta << " " << n;
    }
  }
}

TEST(CertifySpatial, WrapOfPiMeetsTheClosedForm) {
  const double closed = CylinderOptimalEnergy(0.95, M_PI, 2.0, 6);
  for (const double tol : {1e-6, 1e-10}) {
    const CertifyResult r = CertifyWrap(tol);
    EXPECT_EQ(r.status, CertifyStatus::kCertified) << r.reason;
    EXPECT_GT(r.spatial_splits, 0);
    EXPECT_LE(r.lower_bound, closed);
    // The search stops once the bound is within tol of its incumbent, the
    // closed form itself here: the bound meets it to tol (1e-10 at most).
    EXPECT_NEAR(r.lower_bound, closed, std::max(tol, 1e-10) * closed) << tol;
    EXPECT_LE((r.upper_bound - r.lower_bound) / r.upper_bound, tol);
  }
}

TEST(CertifySpatial, CertificateWithSplitsChecks) {
  const CertifyResult r = CertifyWrap(1e-6);
  ASSERT_EQ(r.status, CertifyStatus::kCertified) << r.reason;
  const nlohmann::json c = nlohmann::json::parse(r.certificate.dump());
  const CheckResult k = CheckCertificate(c);
  ASSERT_TRUE(k.valid) << k.reason;
  EXPECT_EQ(k.lower_bound, r.lower_bound);
  int splits = 0;
  for (const nlohmann::json& n : c["tree"]) splits += n.contains("split");
  EXPECT_EQ(splits, r.spatial_splits);
}

TEST(CertifySpatial, RejectsTamperedSplitsAndCuts) {
  // At 1e-10 the splits' children need dual solves of their own, whose
  // leaves carry positive cut multipliers to tamper with.
  const CertifyResult r = CertifyWrap(1e-10);
  ASSERT_EQ(r.status, CertifyStatus::kCertified) << r.reason;
  const nlohmann::json& c = r.certificate;
  // A changed cut multiplier.
  int changed = 0;
  for (size_t l = 0; l < c["leaves"].size() && changed < 6; ++l) {
    const nlohmann::json& leaf = c["leaves"][l];
    if (leaf.contains("kind")) continue;
    for (size_t i = 0; i < leaf["cut_multipliers"].size(); ++i) {
      const double v = leaf["cut_multipliers"][i].get<double>();
      if (!(v > 1e-6)) continue;
      for (const double factor : {1.5, 0.5}) {
        nlohmann::json bad = c;
        bad["leaves"][l]["cut_multipliers"][i] = v * factor;
        EXPECT_FALSE(CheckCertificate(bad).valid) << "leaf " << l;
      }
      ++changed;
      break;
    }
  }
  EXPECT_GT(changed, 0);
  // A negative cut multiplier, and one missing.
  bool negated = false;
  for (size_t l = 0; l < c["leaves"].size() && !negated; ++l) {
    const nlohmann::json& leaf = c["leaves"][l];
    if (leaf.contains("kind") || leaf["cut_multipliers"].empty()) continue;
    nlohmann::json bad = c;
    bad["leaves"][l]["cut_multipliers"][0] = -1e-3;
    EXPECT_FALSE(CheckCertificate(bad).valid);
    bad = c;
    bad["leaves"][l]["cut_multipliers"].erase(0);
    EXPECT_FALSE(CheckCertificate(bad).valid);
    negated = true;
  }
  EXPECT_TRUE(negated);
  // A dropped leaf under a split.
  bool dropped = false;
  for (size_t l = 0; l < c["leaves"].size() && !dropped; ++l) {
    const int node = c["leaves"][l]["node"].get<int>();
    if (c["tree"][node]["face"].get<int>() != -1 || node == 0) continue;
    nlohmann::json bad = c;
    bad["leaves"].erase(l);
    EXPECT_FALSE(CheckCertificate(bad).valid);
    dropped = true;
  }
  EXPECT_TRUE(dropped);
  // Slabs that no longer cover the range, a split point off its interval,
  // a range from a ball at a larger energy than the claim allows.
  int tampered = 0;
  for (size_t k = 0; k < c["tree"].size() && tampered < 4; ++k) {
    if (!c["tree"][k].contains("split")) continue;
    ++tampered;
    const nlohmann::json& s = c["tree"][k]["split"];
    const double lo = s["lo"].get<double>(), hi = s["hi"].get<double>();
    const double width = hi - lo;
    nlohmann::json bad = c;
    bad["tree"][k]["split"]["lo"] = lo + 0.25 * width;
    EXPECT_FALSE(CheckCertificate(bad).valid) << "lo of node " << k;
    bad = c;
    bad["tree"][k]["split"]["hi"] = hi - 0.25 * width;
    EXPECT_FALSE(CheckCertificate(bad).valid) << "hi of node " << k;
    bad = c;
    bad["tree"][k]["split"]["at"] = hi + width;
    EXPECT_FALSE(CheckCertificate(bad).valid) << "at of node " << k;
    if (s["range_energy"].is_number()) {
      bad = c;
      bad["tree"][k]["split"]["range_energy"] =
          4.0 * s["range_energy"].get<double>();
      EXPECT_FALSE(CheckCertificate(bad).valid) << "energy of node " << k;
    }
    // One child dropped from the split.
    bad = c;
    bad["tree"][k]["children"].erase(1);
    EXPECT_FALSE(CheckCertificate(bad).valid) << "children of node " << k;
  }
  EXPECT_GT(tampered, 0);
}

}  // namespace
}  // namespace bladepath::certify
