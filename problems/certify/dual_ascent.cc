// The barrier ascent on the dual of one face assignment (MaximiseDual).
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "problems/certify/ascent_cg.h"
#include "problems/certify/block_tridiag.h"
#include "problems/certify/dual_bound.h"
#include "problems/certify/dual_terms.h"

namespace bladepath::certify {

using internal::BuildDiag;
using internal::kOff;
using internal::SoundLagrangian;

namespace {

// The dual and the barrier at one lambda.
struct DualPoint {
  bool ok = false;
  BlockTridiagCholesky chol;
  std::vector<Mat3> diag;  // of H
  BlockVector x;           // free waypoints of argmin_p L
  Path full;               // x with the fixed ends
  double dual = 0.0;
  double phi = 0.0;  // dual + t (sum log lambda + log det H)
};

using internal::Row;
using internal::Terms;

double PlainLagrangian(const QuadricPath& qp, const Terms& terms,
                       const Eigen::VectorXd& lambda, const Path& p) {
  double value, error;
  SoundLagrangian(qp, terms, lambda, p, &value, &error);
  return value;
}

bool Evaluate(const QuadricPath& qp, const Terms& terms,
              const Eigen::VectorXd& lambda, double t, DualPoint* pt) {
  pt->ok = false;
  BuildDiag(qp, terms, lambda, &pt->diag, nullptr);
  if (!pt->chol.Factor(pt->diag, kOff)) return false;
  internal::RhsInto(qp, terms, lambda, &pt->x);
  pt->chol.Solve(&pt->x);
  if (!pt->x.allFinite()) return false;
  internal::FullPathInto(qp, pt->x, &pt->full);
  pt->dual = PlainLagrangian(qp, terms, lambda, pt->full);
  double barrier = pt->chol.LogDet();
  for (const Row& r : terms.rows) {
    if (r.nonneg) barrier += std::log(lambda[r.index]);
  }
  pt->phi = pt->dual + t * barrier;
  pt->ok = std::isfinite(pt->phi);
  return pt->ok;
}

// Storage Derivatives reuses from one Newton step to the next.
struct Workspace {
  std::vector<int> slot_of, wps;
  std::vector<Mat3> blocks;  // w x w, row-major
  std::vector<Mat3> s_fwd, t_inv, t_bwd;
  std::vector<Vec3> g;
};

// Gradient and negated Hessian of phi over the rows' multipliers.
void Derivatives(const QuadricPath& qp, const Terms& terms,
                 const Eigen::VectorXd& lambda, double t, const DualPoint& pt,
                 Workspace* ws, Eigen::VectorXd* grad,
                 Eigen::MatrixXd* neg_hess) {
  const std::vector<Row>& rows = terms.rows;
  const int k = static_cast<int>(rows.size());
  // The distinct waypoints with rows, ascending, and each row's slot.
  const int m = qp.num_free;
  std::vector<int>& slot_of = ws->slot_of;
  std::vector<int>& wps = ws->wps;
  slot_of.assign(m, -1);
  wps.clear();
  for (const Row& r : rows) slot_of[r.waypoint] = 0;
  for (int i = 0; i < m; ++i) {
    if (slot_of[i] >= 0) {
      slot_of[i] = static_cast<int>(wps.size());
      wps.push_back(i);
    }
  }
  const int w = static_cast<int>(wps.size());
  // block(b, a) = [H^{-1}]_{wps[b] wps[a]}.
  std::vector<Mat3>& blocks = ws->blocks;
  blocks.resize(static_cast<size_t>(w) * w);
  const auto block = [&](int b, int a) -> Mat3& {
    return blocks[static_cast<size_t>(b) * w + a];
  };
  // Blocks of H^{-1} from the two Schur-complement sweeps (Meurant 1992):
  // S_i = D_i - off^2 S_{i-1}^{-1}, T_i = D_i - off^2 T_{i+1}^{-1};
  // [H^{-1}]_{jj} = (S_j + T_j - D_j)^{-1} and, below the diagonal,
  // [H^{-1}]_{i+1,j} = -off T_{i+1}^{-1} [H^{-1}]_{ij}.
  const std::vector<Mat3>& d = pt.diag;
  std::vector<Mat3>& s_fwd = ws->s_fwd;
  std::vector<Mat3>& t_inv = ws->t_inv;
  std::vector<Mat3>& t_bwd = ws->t_bwd;
  s_fwd.resize(m);
  t_inv.resize(m);
  t_bwd.resize(m);
  const double off2 = kOff * kOff;
  for (int i = 0; i < m; ++i) {
    s_fwd[i] = i == 0 ? d[0] : Mat3(d[i] - off2 * s_fwd[i - 1].inverse());
  }
  for (int i = m - 1; i >= 0; --i) {
    t_bwd[i] = i == m - 1 ? d[i] : Mat3(d[i] - off2 * t_inv[i + 1]);
    t_inv[i] = t_bwd[i].inverse();
  }
  for (int a = 0; a < w; ++a) {
    const int j = wps[a];
    Mat3 col = (s_fwd[j] + t_bwd[j] - d[j]).inverse();
    block(a, a) = col;
    int next = a + 1;
    for (int i = j + 1; next < w; ++i) {
      col = -kOff * t_inv[i] * col;
      if (i == wps[next]) {
        block(next, a) = col;
        block(a, next) = col.transpose();
        ++next;
      }
    }
  }
  std::vector<Vec3>& g = ws->g;
  g.resize(k);
  for (int a = 0; a < k; ++a) {
    const Row& r = rows[a];
    g[a] = 2.0 * r.q.A * pt.x.row(r.waypoint).transpose() + r.q.b;
  }
  grad->resize(k);
  neg_hess->resize(k, k);
  for (int a = 0; a < k; ++a) {
    const Row& ra = rows[a];
    const int sa = slot_of[ra.waypoint];
    const Vec3 xa = pt.x.row(ra.waypoint).transpose();
    const double f = ra.q.c + ra.q.b.dot(xa) + xa.dot(ra.q.A * xa);
    double gr = f + t * 2.0 * (block(sa, sa) * ra.q.A).trace();
    if (ra.nonneg) gr += t / lambda[ra.index];
    (*grad)[a] = gr;
    const bool curved_a = !ra.q.A.isZero(0.0);
    for (int b = 0; b <= a; ++b) {
      const Row& rb = rows[b];
      // [H^{-1}]_{j_a j_b}.
      const Mat3& x = block(sa, slot_of[rb.waypoint]);
      double h = g[a].dot(x * g[b]);
      // tr(X A_b X^T A_a): zero where either is a plane.
      if (curved_a && !rb.q.A.isZero(0.0)) {
        const Mat3 left = x * rb.q.A;
        const Mat3 right = x.transpose() * ra.q.A;
        h += 4.0 * t * (left.array() * right.transpose().array()).sum();
      }
      if (a == b && ra.nonneg) {
        h += t / (lambda[ra.index] * lambda[ra.index]);
      }
      (*neg_hess)(a, b) = (*neg_hess)(b, a) = h;
    }
  }
}

}  // namespace

DualResult MaximiseDual(const QuadricPath& qp, const Assignment& sigma,
                        const Eigen::VectorXd& lambda0,
                        const DualOptions& options) {
  return MaximiseDual(qp, sigma, {}, lambda0, options);
}

DualResult MaximiseDual(const QuadricPath& qp, const Assignment& sigma,
                        const std::vector<Cut>& cuts,
                        const Eigen::VectorXd& lambda0,
                        const DualOptions& options) {
  const int m = qp.num_free;
  const int size = m + static_cast<int>(cuts.size());
  DualResult r;
  Terms terms;
  std::string why;
  if (!internal::MakeTerms(qp, sigma, cuts, &terms, &why)) {
    r.lambda = Eigen::VectorXd::Zero(size);
    r.sound.reason = why;
    r.dual_value = -std::numeric_limits<double>::infinity();
    return r;
  }
  const std::vector<Row>& rows = terms.rows;
  const int k = static_cast<int>(rows.size());
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(size);
  for (const Row& row : rows) {
    double l = lambda0.size() == size ? lambda0[row.index] : 0.0;
    if (!std::isfinite(l)) l = 0.0;
    if (row.nonneg) l = std::max(l, 1e-8);
    lambda[row.index] = l;
  }
  int nonneg = 0;
  for (const Row& row : rows) nonneg += row.nonneg;
  DualPoint pt;
  // Shrink towards 0 (where H = 2 L (x) I is PD) until H is PD.
  for (int tries = 0; tries < 80 && !Evaluate(qp, terms, lambda, 0.0, &pt);
       ++tries) {
    lambda *= 0.5;
  }
  if (pt.ok && k > 0) {
    const double nu = nonneg + 3.0 * m;
    const double scale = std::max(std::abs(pt.dual), 1e-300);
    // A warm start is near the optimum already: a smaller first t.
    const bool warm =
        lambda0.size() == size && lambda0.cwiseAbs().maxCoeff() > 0;
    double t = (warm ? 1e-5 : 1e-3) * scale / nu;
    Evaluate(qp, terms, lambda, t, &pt);
    Eigen::VectorXd grad, next, step;
    Eigen::MatrixXd neg_hess;
    Workspace ws;
    DualPoint trial;
    while (r.newton_steps < options.max_newton) {
      // Centre for this t.
      bool centred = false;
      for (int inner = 0; inner < 40 && r.newton_steps < options.max_newton;
           ++inner) {
        ++r.newton_steps;
        if (k > internal::kMatrixFreeRows) {
          internal::MatrixFreeStep(qp, terms, lambda, t, pt.diag, pt.chol, pt.x,
                                   &grad, &step);
        } else {
          Derivatives(qp, terms, lambda, t, pt, &ws, &grad, &neg_hess);
          const double ridge = 1e-14 * (neg_hess.trace() / k + 1.0);
          neg_hess.diagonal().array() += ridge;
          step = neg_hess.ldlt().solve(grad);
        }
        const double decrement = grad.dot(step);
        if (!std::isfinite(decrement)) break;
        if (decrement <= 0.1 * t) {
          centred = true;
          break;
        }
        double s = 1.0;
        for (int a = 0; a < k; ++a) {
          if (rows[a].nonneg && step[a] < 0.0) {
            s = std::min(s, -0.99 * lambda[rows[a].index] / step[a]);
          }
        }
        bool moved = false;
        for (int ls = 0; ls < 50; ++ls, s *= 0.5) {
          next = lambda;
          for (int a = 0; a < k; ++a) next[rows[a].index] += s * step[a];
          if (Evaluate(qp, terms, next, t, &trial) &&
              trial.phi >= pt.phi + 1e-4 * s * decrement) {
            lambda.swap(next);
            std::swap(pt, trial);
            moved = true;
            break;
          }
        }
        if (!moved) {
          centred = true;  // no progress at round-off: as centred as it gets
          break;
        }
        if (pt.dual >= options.stop_above) break;
      }
      if (pt.dual >= options.stop_above) break;
      if (centred && t * nu <= options.rel_tol * std::abs(pt.dual)) break;
      // Near the central path the dual optimum is at most about t nu
      // above: a node that cannot reach stop_above is branched anyway.
      if (centred && options.stop_if_unreachable &&
          pt.dual + 2.0 * t * nu < options.stop_above) {
        break;
      }
      if (centred) {
        t *= 0.02;
        Evaluate(qp, terms, lambda, t, &pt);
      }
    }
  }
  r.dual_value = pt.ok ? pt.dual : -std::numeric_limits<double>::infinity();
  // Multipliers that could underflow in the checker's products carry no
  // bound worth keeping.
  bool zeroed = false;
  for (int i = 0; i < size; ++i) {
    if (lambda[i] != 0.0 && std::abs(lambda[i]) < 1e-100) {
      lambda[i] = 0.0;
      zeroed = true;
    }
  }
  r.lambda = lambda;
  // pt holds H's factor and argmin L at this lambda unless one was zeroed.
  r.sound = pt.ok && !zeroed
                ? internal::VerifyAtMinimiser(qp, sigma, cuts, lambda, pt.chol,
                                              pt.x, &r.minimiser)
                : VerifyBound(qp, sigma, cuts, lambda, 0.0, &r.minimiser);
  // Multipliers on the boundary of positive definiteness leave no margin
  // to prove: H(theta lambda) = theta H(lambda) + (1 - theta) 2 L (x) I
  // has one, and by concavity d(theta lambda) >= theta d(lambda) +
  // (1 - theta) d(0) loses little.
  for (const double eps : {1e-9, 1e-7, 1e-5, 1e-3, 1e-1}) {
    if (r.sound.valid) break;
    const Eigen::VectorXd shrunk = (1.0 - eps) * lambda;
    Path minimiser;
    const SoundBound s = VerifyBound(qp, sigma, cuts, shrunk, 0.0, &minimiser);
    if (s.valid) {
      r.lambda = shrunk;
      r.sound = s;
      r.minimiser = minimiser;
    }
  }
  return r;
}

}  // namespace bladepath::certify
