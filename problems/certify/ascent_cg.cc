// The barrier ascent's matrix-free Newton step (ascent_cg.h).
#include "problems/certify/ascent_cg.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace bladepath::certify::internal {
namespace {

constexpr int kMaxCgIterations = 200;
constexpr double kCgTolerance = 1e-10;  // of the preconditioned residual

// What N's products need: H's Schur-complement sweeps (MakeSchurSweeps)
// and the span of the rows' waypoints.
struct Sweeps : SchurSweeps {
  int first = 0, last = -1;  // the rows' waypoints lie in [first, last]
};

// N v, without the diagonal terms (added by the caller).
class Operator {
 public:
  Operator(const Terms& terms, const std::vector<Vec3>& g, const Sweeps& sw,
           const BlockTridiagCholesky& chol, double t, int m)
      : rows_(terms.rows), g_(g), sw_(sw), chol_(chol), t_(t), m_(m) {
    for (const Row& r : rows_) curved_ = curved_ || !r.q.A.isZero(0.0);
    d_hess_.resize(m);
    ds_.resize(m);
    dt_.resize(m);
  }

  void Apply(const Eigen::VectorXd& v, Eigen::VectorXd* out) {
    const int k = static_cast<int>(rows_.size());
    // G^T H^-1 G v: one banded solve.
    u_.setZero(m_, 3);
    for (int a = 0; a < k; ++a) {
      u_.row(rows_[a].waypoint) += v[a] * g_[a].transpose();
    }
    chol_.Solve(&u_);
    out->resize(k);
    for (int a = 0; a < k; ++a) {
      (*out)[a] = g_[a].dot(u_.row(rows_[a].waypoint).transpose());
    }
    if (!curved_) return;
    // The log-det term: sum_b 4 tr(X_ab A_b X_ba A_a) v_b
    // = -2 tr(A_a dX_aa), dX = -H^-1 dH H^-1 along dH = blockdiag(2 sum
    // v_b A_b), from the derivative of the sweeps.
    const int lo = sw_.first, hi = sw_.last;
    for (int i = lo; i <= hi; ++i) d_hess_[i].setZero();
    for (int a = 0; a < k; ++a) {
      d_hess_[rows_[a].waypoint] += 2.0 * v[a] * rows_[a].q.A;
    }
    const double off2 = kOff * kOff;
    for (int i = lo; i <= hi; ++i) {
      ds_[i] = d_hess_[i];
      if (i > lo) {
        ds_[i] += off2 * sw_.s_inv[i - 1] * ds_[i - 1] * sw_.s_inv[i - 1];
      }
    }
    for (int i = hi; i >= lo; --i) {
      dt_[i] = d_hess_[i];
      if (i < hi) {
        dt_[i] += off2 * sw_.t_inv[i + 1] * dt_[i + 1] * sw_.t_inv[i + 1];
      }
    }
    for (int a = 0; a < k; ++a) {
      const Row& r = rows_[a];
      if (r.q.A.isZero(0.0)) continue;
      const int j = r.waypoint;
      const Mat3& x = sw_.x_diag[j];
      const Mat3 dx = -x * (ds_[j] + dt_[j] - d_hess_[j]) * x;
      (*out)[a] += -2.0 * t_ * (r.q.A * dx).trace();
    }
  }

 private:
  const std::vector<Row>& rows_;
  const std::vector<Vec3>& g_;
  const Sweeps& sw_;
  const BlockTridiagCholesky& chol_;
  double t_;
  int m_;
  bool curved_ = false;
  BlockVector u_;
  std::vector<Mat3> d_hess_, ds_, dt_;
};

}  // namespace

void MatrixFreeStep(const QuadricPath& qp, const Terms& terms,
                    const Eigen::VectorXd& lambda, double t,
                    const std::vector<Mat3>& diag,
                    const BlockTridiagCholesky& chol, const BlockVector& x,
                    Eigen::VectorXd* grad, Eigen::VectorXd* step) {
  const std::vector<Row>& rows = terms.rows;
  const int k = static_cast<int>(rows.size());
  const int m = qp.num_free;
  Sweeps sw{MakeSchurSweeps(diag, kOff)};
  sw.first = m;
  sw.last = -1;
  for (const Row& r : rows) {
    sw.first = std::min(sw.first, r.waypoint);
    sw.last = std::max(sw.last, r.waypoint);
  }
  std::vector<Vec3> g(k);
  grad->resize(k);
  Eigen::VectorXd precond(k);
  for (int a = 0; a < k; ++a) {
    const Row& r = rows[a];
    const Vec3 xa = x.row(r.waypoint).transpose();
    g[a] = 2.0 * r.q.A * xa + r.q.b;
    const Mat3& xd = sw.x_diag[r.waypoint];
    const double f = r.q.c + r.q.b.dot(xa) + xa.dot(r.q.A * xa);
    double gr = f + t * 2.0 * (xd * r.q.A).trace();
    double h = g[a].dot(xd * g[a]);
    if (!r.q.A.isZero(0.0)) {
      const Mat3 xa_a = xd * r.q.A;
      h += 4.0 * t * (xa_a.array() * xa_a.transpose().array()).sum();
    }
    if (r.nonneg) {
      gr += t / lambda[r.index];
      h += t / (lambda[r.index] * lambda[r.index]);
    }
    (*grad)[a] = gr;
    precond[a] = h;
  }
  // The dense step's ridge, from N's trace.
  const double ridge = 1e-14 * (precond.sum() / k + 1.0);
  Eigen::VectorXd extra(k);  // N's diagonal terms outside the operator
  for (int a = 0; a < k; ++a) {
    const Row& r = rows[a];
    extra[a] = ridge;
    if (r.nonneg) extra[a] += t / (lambda[r.index] * lambda[r.index]);
    precond[a] += ridge;
    if (!(precond[a] > 0.0) || !std::isfinite(precond[a])) precond[a] = 1.0;
  }
  Operator op(terms, g, sw, chol, t, m);
  // Preconditioned CG on N step = grad, from step = 0.
  step->setZero(k);
  Eigen::VectorXd r = *grad;
  Eigen::VectorXd z = r.cwiseQuotient(precond);
  Eigen::VectorXd p = z;
  Eigen::VectorXd np(k);
  double rz = r.dot(z);
  const double stop = kCgTolerance * kCgTolerance * rz;
  for (int it = 0; it < kMaxCgIterations && rz > stop; ++it) {
    op.Apply(p, &np);
    np += extra.cwiseProduct(p);
    const double pnp = p.dot(np);
    if (!(pnp > 0.0) || !std::isfinite(pnp)) break;
    const double alpha = rz / pnp;
    *step += alpha * p;
    r -= alpha * np;
    z = r.cwiseQuotient(precond);
    const double rz_next = r.dot(z);
    p = z + (rz_next / rz) * p;
    rz = rz_next;
  }
  if (step->isZero(0.0)) *step = grad->cwiseQuotient(precond);
}

}  // namespace bladepath::certify::internal
