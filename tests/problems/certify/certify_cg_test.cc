// The barrier ascent's matrix-free Newton step (problems/certify/ascent_cg.h).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "problems/certify/ascent_cg.h"
#include "problems/metrics.h"
#include "tests/problems/certify/certify_test_util.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;
using internal::Row;
using test::Quadrics;

// The dense gradient and Newton system of the barrier, from H^-1's block
// columns (the formulas of dual_ascent.cc's dense step).
void DenseSystem(const QuadricPath& qp, const internal::Terms& terms,
                 const Eigen::VectorXd& lambda, double t,
                 const BlockTridiagCholesky& chol, const BlockVector& x,
                 Eigen::VectorXd* grad, Eigen::MatrixXd* n) {
  const std::vector<Row>& rows = terms.rows;
  const int k = static_cast<int>(rows.size());
  std::vector<std::vector<Mat3>> cols(qp.num_free);
  for (int j = 0; j < qp.num_free; ++j) chol.InverseColumn(j, &cols[j]);
  grad->resize(k);
  n->resize(k, k);
  for (int a = 0; a < k; ++a) {
    const Row& ra = rows[a];
    const Vec3 xa = x.row(ra.waypoint).transpose();
    const Vec3 ga = 2.0 * ra.q.A * xa + ra.q.b;
    const Mat3& xaa = cols[ra.waypoint][ra.waypoint];
    (*grad)[a] = ra.q.c + ra.q.b.dot(xa) + xa.dot(ra.q.A * xa) +
                 2.0 * t * (xaa * ra.q.A).trace() +
                 (ra.nonneg ? t / lambda[ra.index] : 0.0);
    for (int b = 0; b < k; ++b) {
      const Row& rb = rows[b];
      const Vec3 xb = x.row(rb.waypoint).transpose();
      const Vec3 gb = 2.0 * rb.q.A * xb + rb.q.b;
      const Mat3& xab = cols[rb.waypoint][ra.waypoint];
      double h = ga.dot(xab * gb) +
                 4.0 * t * (xab * rb.q.A * xab.transpose() * ra.q.A).trace();
      if (a == b && ra.nonneg) h += t / (lambda[ra.index] * lambda[ra.index]);
      (*n)(a, b) = h;
    }
  }
}

// The matrix-free step solves the dense Newton system: a cylinder's side
// face (curved rows) and the middle part's faces (planes and quadrics),
// both modes, multipliers random where H stays positive definite.
TEST(CertifyCg, StepSolvesTheDenseNewtonSystem) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::string middle =
      std::string(BLADEPATH_SOURCE_DIR) + "/problems/middle.json";
  for (const std::string mode : {"outside", "on_surface"}) {
    for (int which = 0; which < 2; ++which) {
      Problem p = which == 0 ? ParseProblem(CylinderProblemJson(
                                   0.95, 0.8 * M_PI, 2.0, 60, mode))
                             : LoadProblem(middle);
      if (which == 1 && mode == "on_surface") {
        p.feasibility = Feasibility::kOnSurface;
      }
      const QuadricPath qp = Quadrics(p);
      const int faces = static_cast<int>(qp.faces.size());
      Assignment sigma(qp.num_free, -1);
      for (int i = 0; i < qp.num_free; ++i) {
        if (u(rng) < 0.8) sigma[i] = static_cast<int>(u(rng) * faces);
      }
      internal::Terms terms;
      std::string why;
      ASSERT_TRUE(internal::MakeTerms(qp, sigma, {}, &terms, &why)) << why;
      Eigen::VectorXd lambda = Eigen::VectorXd::Zero(qp.num_free);
      for (const Row& r : terms.rows) {
        lambda[r.index] = r.nonneg ? u(rng) + 1e-3 : u(rng) - 0.5;
      }
      // Halved until H is positive definite.
      std::vector<Mat3> diag;
      BlockTridiagCholesky chol;
      bool pd = false;
      for (int tries = 0; tries < 60 && !pd; ++tries) {
        lambda *= 0.5;
        internal::BuildDiag(qp, terms, lambda, &diag, nullptr);
        pd = chol.Factor(diag, internal::kOff);
      }
      ASSERT_TRUE(pd) << mode << which;
      BlockVector x = internal::Rhs(qp, terms, lambda);
      chol.Solve(&x);
      for (const double t : {1e-2, 1e-6}) {
        Eigen::VectorXd grad, step, dense_grad;
        Eigen::MatrixXd n;
        internal::MatrixFreeStep(qp, terms, lambda, t, diag, chol, x, &grad,
                                 &step);
        DenseSystem(qp, terms, lambda, t, chol, x, &dense_grad, &n);
        const std::string what = mode + " problem " + std::to_string(which) +
                                 " t " + std::to_string(t);
        EXPECT_LE((grad - dense_grad).norm(), 1e-12 * dense_grad.norm())
            << what;
        const Eigen::VectorXd dense = n.ldlt().solve(dense_grad);
        EXPECT_LE((step - dense).norm(), 1e-6 * dense.norm()) << what;
        EXPECT_GT(grad.dot(step), 0.0) << what;
      }
    }
  }
}

// Above kMatrixFreeRows the ascent takes the matrix-free step: a cylinder
// wrap with every waypoint on its side face still reaches the closed form.
TEST(CertifyCg, AscentAboveTheDenseLimitIsTight) {
  const int n = internal::kMatrixFreeRows + 102;
  for (const std::string mode : {"outside", "on_surface"}) {
    const Problem p =
        ParseProblem(CylinderProblemJson(0.95, 0.8 * M_PI, 2.0, n, mode));
    const QuadricPath qp = Quadrics(p);
    ASSERT_GT(qp.num_free, internal::kMatrixFreeRows);
    const DualResult r = MaximiseDual(qp, Assignment(qp.num_free, 0), {});
    ASSERT_TRUE(r.sound.valid) << r.sound.reason;
    const double e = CylinderOptimalEnergy(0.95, 0.8 * M_PI, 2.0, n);
    EXPECT_LE(r.sound.bound, e) << mode;
    EXPECT_NEAR(r.sound.bound, e, 1e-9 * e)
        << mode << " steps " << r.newton_steps;
  }
}

}  // namespace
}  // namespace bladepath::certify
