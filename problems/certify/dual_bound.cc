#include "problems/certify/dual_bound.h"

#include <cmath>

#include "problems/certify/block_tridiag.h"
#include "problems/certify/dual_terms.h"
#include "problems/certify/rounding.h"
#include "problems/metrics.h"

namespace bladepath::certify {
namespace {

using internal::BuildDiag;
using internal::FullPath;
using internal::kOff;
using internal::Rhs;
using internal::SoundGradientSquared;
using internal::SoundLagrangian;

BlockVector Multiply(const std::vector<Mat3>& diag, const BlockVector& v) {
  const int m = static_cast<int>(diag.size());
  BlockVector r(m, 3);
  for (int i = 0; i < m; ++i) {
    Vec3 s = diag[i] * v.row(i).transpose();
    if (i > 0) s += kOff * v.row(i - 1).transpose();
    if (i + 1 < m) s += kOff * v.row(i + 1).transpose();
    r.row(i) = s.transpose();
  }
  return r;
}

// An estimate of lambda_min(H) (from above) by inverse iteration.
double MinEigenvalueEstimate(const std::vector<Mat3>& diag,
                             const BlockTridiagCholesky& chol) {
  const int m = static_cast<int>(diag.size());
  BlockVector v(m, 3);
  for (int i = 0; i < m; ++i) {
    v.row(i) = Vec3(1.0, 0.5 + 0.01 * i, 0.25 - 0.003 * i).transpose();
  }
  for (int it = 0; it < 3; ++it) {
    v /= v.norm();
    chol.Solve(&v);
  }
  v /= v.norm();
  return (v.array() * Multiply(diag, v).array()).sum();
}

}  // namespace

bool ToQuadricPath(const Problem& problem, QuadricPath* out,
                   std::string* reason) {
  out->start = problem.start;
  out->goal = problem.goal;
  out->num_free = NumFree(problem);
  out->on_surface = problem.feasibility == Feasibility::kOnSurface;
  out->faces.clear();
  for (int m = 0; m < problem.solid->num_faces(); ++m) {
    const QuadricCoefficients* q = problem.solid->face(m).quadric();
    if (!q) {
      *reason = "face '" + problem.solid->face(m).name() +
                "' is not a quadric: no sound bound applies";
      return false;
    }
    out->faces.push_back(*q);
  }
  return true;
}

SoundBound VerifyBound(const QuadricPath& qp, const Assignment& sigma,
                       const Eigen::VectorXd& lambda, double shift,
                       Path* minimiser) {
  return VerifyBound(qp, sigma, {}, lambda, shift, minimiser);
}

namespace {

// The sign rules of the multipliers; false with the reason.
bool AllowedMultipliers(const QuadricPath& qp, const Assignment& sigma, int k,
                        const Eigen::VectorXd& lambda, std::string* reason) {
  const int m = qp.num_free;
  if (static_cast<int>(sigma.size()) != m || lambda.size() != m + k) {
    *reason = "assignment or multipliers of the wrong size";
    return false;
  }
  for (int i = 0; i < m; ++i) {
    if (sigma[i] < -1 || sigma[i] >= static_cast<int>(qp.faces.size())) {
      *reason = "face index out of range at waypoint " + std::to_string(i);
      return false;
    }
    if (!std::isfinite(lambda[i]) || (sigma[i] < 0 && lambda[i] != 0.0) ||
        (!qp.on_surface && lambda[i] < 0.0)) {
      *reason = "multiplier of waypoint " + std::to_string(i) +
                " is not allowed (sign, unassigned or not finite)";
      return false;
    }
  }
  for (int c = 0; c < k; ++c) {
    if (!std::isfinite(lambda[m + c]) || lambda[m + c] < 0.0) {
      *reason = "multiplier of cut " + std::to_string(c) +
                " is not allowed (negative or not finite)";
      return false;
    }
  }
  return true;
}

// Steps 1-3 of docs/certify.md at lambda. The proof uses H's blocks as
// BuildDiag computes them here and the point x (any x gives a valid bound;
// the minimiser a tight one); `chol` (of H) only picks the first shift.
SoundBound ProveAt(const QuadricPath& qp, const internal::Terms& terms,
                   const Eigen::VectorXd& lambda,
                   const BlockTridiagCholesky& chol, const BlockVector& x,
                   double shift, Path* minimiser) {
  SoundBound s;
  std::vector<Mat3> diag, diag_abs;
  BuildDiag(qp, terms, lambda, &diag, &diag_abs);
  const Path p = FullPath(qp, x);
  if (minimiser) *minimiser = p;
  if (!p.allFinite()) {
    s.reason = "the minimiser is not finite";
    return s;
  }
  const int roundings = internal::EntryRoundings(qp, terms, lambda);
  if (shift > 0.0) {
    s.mu = VerifiedMinEigenvalue(diag, diag_abs, kOff, shift, roundings);
    s.shift = shift;
  } else {
    double sh = 0.5 * MinEigenvalueEstimate(diag, chol);
    for (int tries = 0; tries < 16 && s.mu == 0.0 && sh > 0.0; ++tries) {
      s.mu = VerifiedMinEigenvalue(diag, diag_abs, kOff, sh, roundings);
      s.shift = sh;
      sh *= 0.25;
    }
  }
  if (!(s.mu > 0.0)) {
    s.reason = "positive definiteness not proven with margin";
    return s;
  }
  double value, error;
  SoundLagrangian(qp, terms, lambda, p, &value, &error);
  const double g2 = SoundGradientSquared(qp, terms, lambda, p);
  const double correction = AboveRounded(g2 / (2.0 * s.mu));
  const double total = AboveRounded(error + correction);
  s.bound = BelowRounded(value - total);
  if (!std::isfinite(s.bound)) {
    s.reason = "the bound is not finite";
    s.bound = -std::numeric_limits<double>::infinity();
    return s;
  }
  s.valid = true;
  return s;
}

}  // namespace

SoundBound VerifyBound(const QuadricPath& qp, const Assignment& sigma,
                       const std::vector<Cut>& cuts,
                       const Eigen::VectorXd& lambda, double shift,
                       Path* minimiser) {
  SoundBound s;
  const int k = static_cast<int>(cuts.size());
  if (!AllowedMultipliers(qp, sigma, k, lambda, &s.reason)) return s;
  internal::Terms terms;
  if (!internal::MakeTerms(qp, sigma, cuts, &terms, &s.reason)) return s;
  std::vector<Mat3> diag;
  BuildDiag(qp, terms, lambda, &diag, nullptr);
  BlockTridiagCholesky chol;
  if (!chol.Factor(diag, kOff)) {
    s.reason = "H(lambda) is not positive definite";
    return s;
  }
  BlockVector x = Rhs(qp, terms, lambda);
  chol.Solve(&x);
  return ProveAt(qp, terms, lambda, chol, x, shift, minimiser);
}

namespace internal {

SoundBound VerifyAtMinimiser(const QuadricPath& qp, const Assignment& sigma,
                             const std::vector<Cut>& cuts,
                             const Eigen::VectorXd& lambda,
                             const BlockTridiagCholesky& chol,
                             const BlockVector& x, Path* minimiser) {
  SoundBound s;
  const int k = static_cast<int>(cuts.size());
  if (!AllowedMultipliers(qp, sigma, k, lambda, &s.reason)) return s;
  Terms terms;
  if (!MakeTerms(qp, sigma, cuts, &terms, &s.reason)) return s;
  if (chol.blocks() != qp.num_free || x.rows() != qp.num_free) {
    s.reason = "factor or minimiser of the wrong size";
    return s;
  }
  return ProveAt(qp, terms, lambda, chol, x, 0.0, minimiser);
}

}  // namespace internal

double KktMultiplier(const QuadricPath& qp, int w, int f, const Path& path) {
  const QuadricCoefficients& q = qp.faces[f];
  const Vec3 p = path.row(w + 1).transpose();
  const Vec3 grad_e =
      2.0 * (2.0 * p - path.row(w).transpose() - path.row(w + 2).transpose());
  const Vec3 grad_f = 2.0 * q.A * p + q.b;
  const double g2 = grad_f.squaredNorm();
  double l = g2 > 0.0 ? -grad_e.dot(grad_f) / g2 : 0.0;
  if (!qp.on_surface) l = std::max(l, 1e-9);
  return l;
}

double KktEstimate(const QuadricPath& qp, const Path& path, int w, int f,
                   double size) {
  if (path.rows() != qp.num_free + 2) return 0.0;
  const QuadricCoefficients& q = qp.faces[f];
  const Vec3 p = path.row(w + 1).transpose();
  const Vec3 grad_f = 2.0 * q.A * p + q.b;
  const double value = p.dot(q.A * p) + q.b.dot(p) + q.c;
  if (!(std::abs(value) <= 1e-8 * size * grad_f.norm())) return 0.0;
  return KktMultiplier(qp, w, f, path);
}

Eigen::VectorXd KktMultipliers(const QuadricPath& qp, const Assignment& sigma,
                               const Path& path) {
  const int m = qp.num_free;
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i) {
    if (sigma[i] >= 0) lambda[i] = KktMultiplier(qp, i, sigma[i], path);
  }
  return lambda;
}

SoundBound PathKktProof(const QuadricPath& qp, const Assignment& sigma,
                        const Path& path, Eigen::VectorXd* lambda) {
  const Eigen::VectorXd kkt = KktMultipliers(qp, sigma, path);
  SoundBound best = VerifyBound(qp, sigma, kkt);
  const Eigen::VectorXd* chosen = &kkt;
  Eigen::VectorXd zeroed;
  // A feasible path's energy bounds its assignment's dual from above: a
  // first proof within 1e-12 of it leaves the second nothing to gain.
  const bool tight =
      best.valid && best.bound >= (1.0 - 1e-12) * PathEnergy(path);
  if (!qp.on_surface && !tight &&
      (kkt.array() > 0.0 && kkt.array() <= 1e-9).any()) {
    zeroed = (kkt.array() > 1e-9).select(kkt, 0.0);
    const SoundBound z = VerifyBound(qp, sigma, zeroed);
    if (z.valid && (!best.valid || z.bound > best.bound)) {
      best = z;
      chosen = &zeroed;
    }
  }
  if (lambda) *lambda = *chosen;
  return best;
}

}  // namespace bladepath::certify
