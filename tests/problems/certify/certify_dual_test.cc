// The Lagrangian dual bound of one face assignment (problems/certify).
#include <gtest/gtest.h>

#include <cmath>

#include "problems/certify/dual_bound.h"
#include "problems/metrics.h"
#include "tests/problems/certify/certify_test_util.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;
using test::Quadrics;

TEST(CertifyDual, CylinderSideAssignmentIsTight) {
  for (double dtheta : {0.3, 0.75 * M_PI, 0.9 * M_PI}) {
    for (int n : {5, 22}) {
      const Problem p = ParseProblem(CylinderProblemJson(0.95, dtheta, 2.0, n));
      const QuadricPath qp = Quadrics(p);
      const Assignment sigma(qp.num_free, 0);
      const DualResult r = MaximiseDual(qp, sigma, {});
      ASSERT_TRUE(r.sound.valid) << r.sound.reason;
      const double e = CylinderOptimalEnergy(0.95, dtheta, 2.0, n);
      EXPECT_NEAR(r.sound.bound, e, 1e-10 * e)
          << "dtheta " << dtheta << " N " << n << " steps " << r.newton_steps;
      EXPECT_LE(r.sound.bound, e);
    }
  }
}

TEST(CertifyDual, RelaxationIsTheStraightLine) {
  const Problem p = ParseProblem(CylinderProblemJson(1.0, 1.0, 1.0, 10));
  const QuadricPath qp = Quadrics(p);
  const Assignment sigma(qp.num_free, -1);
  const SoundBound s =
      VerifyBound(qp, sigma, Eigen::VectorXd::Zero(qp.num_free));
  ASSERT_TRUE(s.valid) << s.reason;
  const double e = (p.goal - p.start).squaredNorm() / 9.0;
  EXPECT_LE(s.bound, e);
  EXPECT_NEAR(s.bound, e, 1e-14);
}

TEST(CertifyDual, RejectsNegativeMultiplierOutside) {
  const Problem p = ParseProblem(CylinderProblemJson(1.0, 1.0, 1.0, 10));
  const QuadricPath qp = Quadrics(p);
  const Assignment sigma(qp.num_free, 0);
  Eigen::VectorXd lambda = Eigen::VectorXd::Constant(qp.num_free, 0.01);
  lambda[3] = -0.01;
  EXPECT_FALSE(VerifyBound(qp, sigma, lambda).valid);
}

TEST(CertifyDual, NotPositiveDefiniteIsRejected) {
  const Problem p = ParseProblem(CylinderProblemJson(1.0, 1.0, 1.0, 10));
  const QuadricPath qp = Quadrics(p);
  const Assignment sigma(qp.num_free, 0);
  // 2 lambda A = -2 lambda diag(1, 1, 0) beats 2 L (x) I once lambda > 4.
  const Eigen::VectorXd lambda = Eigen::VectorXd::Constant(qp.num_free, 5.0);
  EXPECT_FALSE(VerifyBound(qp, sigma, lambda).valid);
}

}  // namespace
}  // namespace bladepath::certify
