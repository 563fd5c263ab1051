// The shortcuts of the per-result bound (result_bound.cc): the inline
// next-double of rounding.h, and the bound proven at the path's own KKT
// multipliers without the barrier ascent. Paths near, on and inside the
// optimum try to break it: the bound may never pass the closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "problems/certify/ball.h"
#include "problems/certify/dual_bound.h"
#include "problems/certify/dual_terms.h"
#include "problems/certify/result_bound.h"
#include "problems/certify/rounding.h"
#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;
using bladepath::testing::LoadPart;

TEST(CertifyQuick, NextUpAndDownAreNextafter) {
  const double inf = std::numeric_limits<double>::infinity();
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double big = std::numeric_limits<double>::max();
  const double norm = std::numeric_limits<double>::min();
  std::vector<double> xs = {0.0,  -0.0, tiny, -tiny, norm,  -norm,  1.0,
                            -1.0, 0.5,  -0.5, 2.0,   -2.0,  big,    -big,
                            inf,  -inf, 0.1,  -0.1,  1e300, -1e-300};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  for (int k = 0; k < 2000; ++k) {
    const double v = std::pow(10.0, exponent(rng));
    xs.push_back(k % 2 ? v : -v);
  }
  for (const double x : xs) {
    // Compare bits: NextUp(-tiny) must be -0.0, not +0.0.
    EXPECT_EQ(std::signbit(NextUp(x)), std::signbit(std::nextafter(x, inf)))
        << x;
    EXPECT_EQ(NextUp(x), std::nextafter(x, inf)) << x;
    EXPECT_EQ(std::signbit(NextDown(x)), std::signbit(std::nextafter(x, -inf)))
        << x;
    EXPECT_EQ(NextDown(x), std::nextafter(x, -inf)) << x;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(NextUp(nan)));
  EXPECT_TRUE(std::isnan(NextDown(nan)));
}

// Waypoint i of the discrete optimum on the cylinder of CylinderProblemJson:
// the helix at radius `radius` (the optimum's radius is the cylinder's).
Path Helix(const Problem& p, double cylinder_radius, double dtheta,
           double radius) {
  const int n = p.num_waypoints - 1;
  Path path(p.num_waypoints, 3);
  for (int i = 0; i <= n; ++i) {
    const double a = dtheta * i / n;
    const double r = i == 0 || i == n ? cylinder_radius : radius;
    path.row(i) << r * std::cos(a), r * std::sin(a),
        p.start.z() + (p.goal.z() - p.start.z()) * i / n;
  }
  path.row(0) = p.start.transpose();
  path.row(n) = p.goal.transpose();
  return path;
}

// At the exact optimum the quick bound is the closed form to round-off.
TEST(CertifyQuick, OptimumGivesTheClosedForm) {
  for (const char* mode : {"outside", "on_surface"}) {
    for (double dtheta : {0.3, 0.5 * M_PI, 0.9 * M_PI}) {
      for (int n : {6, 22, 80}) {
        const Problem p =
            ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, n, mode));
        const double e = CylinderOptimalEnergy(0.95, dtheta, 2.0, n);
        const ResultBound b = BoundFromPath(p, Helix(p, 0.95, dtheta, 0.95));
        EXPECT_EQ(b.method, "assignment_dual") << mode << dtheta << " " << n;
        EXPECT_LE(b.lower_bound, e * (1 + 1e-15)) << mode << dtheta << n;
        EXPECT_GT(b.lower_bound, e * (1 - 1e-12)) << mode << dtheta << n;
      }
    }
  }
}

// Above ResultBoundOptions::max_free_dual (no dual ascent) the optimum's
// own multipliers still prove the closed form; a path inside or noisy
// gets no bound above the optimum.
TEST(CertifyQuick, LargeNOptimumGivesTheClosedForm) {
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const char* mode : {"outside", "on_surface"}) {
    for (int n : {1000, 5000}) {
      const double dtheta = 0.75 * M_PI;
      const Problem p =
          ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, n, mode));
      const double e = CylinderOptimalEnergy(0.95, dtheta, 2.0, n);
      const ResultBound b = BoundFromPath(p, Helix(p, 0.95, dtheta, 0.95));
      // The path's own dual, or where that leaves more than 1e-12 (at
      // N = 5000 its round-off does) the polar bound: both meet e below.
      EXPECT_TRUE(b.method == "assignment_dual" || b.method == "polar")
          << mode << " " << n << " " << b.method << " " << b.reason;
      EXPECT_LE(b.lower_bound, e * (1 + 1e-15)) << mode << " " << n;
      EXPECT_GT(b.lower_bound, e * (1 - 1e-10)) << mode << " " << n;
      for (double scale : {1 - 1e-9, 1 - 1e-6}) {
        Path inside = Helix(p, 0.95, dtheta, 0.95 * scale);
        EXPECT_LE(BoundFromPath(p, inside).lower_bound, e * (1 + 1e-15))
            << mode << " " << n << " radius x " << scale;
        for (int i = 1; i + 1 < inside.rows(); ++i) {
          for (int c = 0; c < 3; ++c) inside(i, c) += 1e-7 * noise(rng);
        }
        EXPECT_LE(BoundFromPath(p, inside).lower_bound, e * (1 + 1e-15))
            << mode << " " << n << " noisy, radius x " << scale;
      }
    }
  }
}

// A path inside the solid has less energy than the optimum: a bound near
// its own energy is not tight, so the quick bound must not stop there.
// The bound of such a path is still the optimum's (the dual optimum of the
// side face's assignment), as the baseline's nn_sa rows record.
TEST(CertifyQuick, PathsInsideStillGetTheOptimumsBound) {
  for (const char* mode : {"outside", "on_surface"}) {
    for (double dtheta : {0.4, 0.7 * M_PI}) {
      const Problem p =
          ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, 22, mode));
      const double e = CylinderOptimalEnergy(0.95, dtheta, 2.0, 22);
      for (double scale : {0.5, 0.9, 1 - 1e-6}) {
        const Path inside = Helix(p, 0.95, dtheta, 0.95 * scale);
        const ResultBound b = BoundFromPath(p, inside);
        EXPECT_LE(b.lower_bound, e * (1 + 1e-15)) << mode << scale;
        EXPECT_GT(b.lower_bound, e * (1 - 1e-9))
            << mode << " " << dtheta << " radius x " << scale << " "
            << b.method;
      }
    }
  }
}

// Paths inside the cylinder have less energy than the optimum, and their
// KKT multipliers make them look stationary: the bound must still stay at
// or below the optimum. Paths outside, and noisy ones, likewise.
TEST(CertifyQuick, PathsInsideAndAroundNeverPassTheOptimum) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  int checked = 0;
  for (const char* mode : {"outside", "on_surface"}) {
    for (double dtheta : {0.4, 0.7 * M_PI, 0.95 * M_PI}) {
      for (int n : {6, 22}) {
        const Problem p =
            ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, n, mode));
        const double e = CylinderOptimalEnergy(0.95, dtheta, 2.0, n);
        for (double scale : {1 - 1e-3, 1 - 1e-6, 1 - 1e-9, 1 - 1e-12, 1 + 1e-12,
                             1 + 1e-9, 1 + 1e-6, 1 + 1e-3}) {
          const Path helix = Helix(p, 0.95, dtheta, 0.95 * scale);
          const ResultBound b = BoundFromPath(p, helix);
          EXPECT_LE(b.lower_bound, e * (1 + 1e-15))
              << mode << " " << dtheta << " " << n << " radius x " << scale;
          ++checked;
          for (double sigma : {1e-10, 1e-7, 1e-4}) {
            Path noisy = helix;
            for (int i = 1; i + 1 < noisy.rows(); ++i) {
              for (int c = 0; c < 3; ++c) noisy(i, c) += sigma * noise(rng);
            }
            const ResultBound bn = BoundFromPath(p, noisy);
            EXPECT_LE(bn.lower_bound, e * (1 + 1e-15))
                << mode << " " << dtheta << " " << n << " noise " << sigma;
            ++checked;
          }
        }
      }
    }
  }
  EXPECT_EQ(checked, 2 * 3 * 2 * 8 * 4);
}

// F of a quadric at p.
double FaceAt(const QuadricCoefficients& q, const Vec3& p) {
  return p.dot(q.A * p) + q.b.dot(p) + q.c;
}

// BallExcludesOtherFaces is the pairwise BallExcludes over every waypoint
// and other face; and wherever a ball is said to miss a face, points of
// that ball (on its sphere, where it is nearest the face) keep F > 0
// (outside) or F != 0 (on_surface) there.
TEST(CertifyQuick, BallExclusionMatchesPairsAndHoldsOnTheSphere) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int excluded = 0, agreed = 0;
  for (const char* part : {"root", "middle", "tip"}) {
    for (const char* mode : {"outside", "on_surface"}) {
      const Problem p = LoadPart(part, mode);
      QuadricPath qp;
      std::string why;
      ASSERT_TRUE(ToQuadricPath(p, &qp, &why)) << why;
      const int n = qp.num_free + 1;
      const double chord = (qp.goal - qp.start).squaredNorm() / n;
      const int faces = static_cast<int>(qp.faces.size());
      for (int trial = 0; trial < 40; ++trial) {
        const double energy = chord * (1.0 + 2.0 * unit(rng));
        Assignment sigma(qp.num_free);
        bool pairs = true;
        for (int i = 0; i < qp.num_free; ++i) {
          sigma[i] = static_cast<int>(unit(rng) * faces) % faces;
          for (int m = 0; m < faces; ++m) {
            if (m == sigma[i] || !BallExcludes(qp, i, m, energy)) {
              pairs = pairs && m == sigma[i];
              continue;
            }
            ++excluded;
            // The exact ball: centre c_i, radius^2 (E - chord) i (n-i) / n.
            const double k = i + 1;
            const Vec3 c = ((n - k) * qp.start + k * qp.goal) / n;
            const double r = std::sqrt((energy - chord) * k * (n - k) / n);
            for (int s = 0; s < 50; ++s) {
              Vec3 d(normal(rng), normal(rng), normal(rng));
              const Vec3 q = c + r * (1 - 1e-12) * d.normalized();
              const double f = FaceAt(qp.faces[m], q);
              EXPECT_TRUE(qp.on_surface ? f != 0.0 : f > 0.0)
                  << part << " " << mode << " waypoint " << i << " face " << m;
            }
          }
        }
        EXPECT_EQ(BallExcludesOtherFaces(qp, sigma, energy), pairs)
            << part << " " << mode << " energy " << energy;
        ++agreed;
      }
    }
  }
  EXPECT_EQ(agreed, 3 * 2 * 40);
  EXPECT_GT(excluded, 0);
}

// The ascent's final proof reuses its factor and minimiser: with those it
// gives VerifyBound's bits; with a wrong point or another matrix's factor
// the bound only loosens, never passes the closed form.
TEST(CertifyQuick, ProofFromTheAscentsFactorMatchesAndCannotBeFooled) {
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 1.0);
  int fooled_valid = 0;
  for (const char* mode : {"outside", "on_surface"}) {
    for (double dtheta : {0.5, 0.8 * M_PI}) {
      const Problem p =
          ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, 22, mode));
      const double e = CylinderOptimalEnergy(0.95, dtheta, 2.0, 22);
      QuadricPath qp;
      std::string why;
      ASSERT_TRUE(ToQuadricPath(p, &qp, &why)) << why;
      const Assignment sigma(qp.num_free, 0);  // the side
      const DualResult d = MaximiseDual(qp, sigma, {});
      ASSERT_TRUE(d.sound.valid) << d.sound.reason;
      EXPECT_LE(d.sound.bound, e * (1 + 1e-15));
      EXPECT_GT(d.sound.bound, e * (1 - 1e-10));
      internal::Terms terms;
      ASSERT_TRUE(internal::MakeTerms(qp, sigma, {}, &terms, &why));
      std::vector<Mat3> diag;
      internal::BuildDiag(qp, terms, d.lambda, &diag, nullptr);
      BlockTridiagCholesky chol;
      ASSERT_TRUE(chol.Factor(diag, internal::kOff));
      BlockVector x = internal::Rhs(qp, terms, d.lambda);
      chol.Solve(&x);
      const SoundBound same = internal::VerifyAtMinimiser(
          qp, sigma, {}, d.lambda, chol, x, nullptr);
      const SoundBound plain = VerifyBound(qp, sigma, d.lambda);
      ASSERT_TRUE(same.valid);
      EXPECT_EQ(same.bound, plain.bound) << mode << dtheta;
      // The factor of the relaxation (lambda = 0) and a noisy point.
      std::vector<Mat3> flat;
      internal::BuildDiag(qp, terms, Eigen::VectorXd::Zero(qp.num_free), &flat,
                          nullptr);
      BlockTridiagCholesky other;
      ASSERT_TRUE(other.Factor(flat, internal::kOff));
      for (double sigma_x : {0.0, 1e-8, 1e-4, 1e-1}) {
        BlockVector y = x;
        for (int i = 0; i < y.rows(); ++i) {
          for (int c = 0; c < 3; ++c) y(i, c) += sigma_x * noise(rng);
        }
        const SoundBound fooled = internal::VerifyAtMinimiser(
            qp, sigma, {}, d.lambda, other, y, nullptr);
        if (fooled.valid) {
          ++fooled_valid;
          EXPECT_LE(fooled.bound, e * (1 + 1e-15)) << mode << sigma_x;
          EXPECT_LE(fooled.bound, plain.bound * (1 + 1e-15)) << mode;
        }
      }
      // A negative multiplier outside is refused as by VerifyBound.
      if (std::string(mode) == "outside") {
        Eigen::VectorXd bad = d.lambda;
        bad[3] = -1.0;
        EXPECT_FALSE(
            internal::VerifyAtMinimiser(qp, sigma, {}, bad, chol, x, nullptr)
                .valid);
      }
    }
  }
  EXPECT_GE(fooled_valid, 8);  // the wrong inputs were proven from
}

}  // namespace
}  // namespace bladepath::certify
