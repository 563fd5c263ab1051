#include "problems/certify/ball.h"

#include <cmath>

#include "problems/certify/rounding.h"

namespace bladepath::certify {

namespace {

// The ball of waypoint `free_waypoint` at `energy`: centre as computed and
// a radius, rounded up, whose ball about it contains the exact one. False
// if the arguments are out of range.
bool Ball(const QuadricPath& qp, int free_waypoint, double energy, Vec3* c,
          double* radius) {
  if (free_waypoint < 0 || free_waypoint >= qp.num_free) return false;
  if (!std::isfinite(energy)) return false;
  const double n = qp.num_free + 1;
  const double i = free_waypoint + 1;
  // Radius: r^2 = (energy - |g - s|^2 / n) i (n - i) / n, rounded up.
  double d2 = 0.0;
  for (int j = 0; j < 3; ++j) {
    const double d = qp.goal[j] - qp.start[j];
    d2 += d * d;
  }
  const double d2_low = BelowRounded(d2 * (1.0 - Gamma(6)));
  const double excess = AboveRounded(energy - BelowRounded(d2_low / n));
  double r = 0.0;
  if (excess > 0.0) {
    const double r2 = AboveRounded(AboveRounded(excess * (i * (n - i))) / n);
    r = AboveRounded(std::sqrt(r2));
  }
  // The centre ((n - i) s + i g) / n as computed, within gamma_3 of exact
  // per component: the ball about it grown by that contains the exact one.
  double centre_err2 = 0.0;
  for (int j = 0; j < 3; ++j) {
    (*c)[j] = ((n - i) * qp.start[j] + i * qp.goal[j]) / n;
    const double e =
        Gamma(3) * 1.01 *
        (((n - i) * std::abs(qp.start[j]) + i * std::abs(qp.goal[j])) / n);
    centre_err2 += e * e;
  }
  *radius = AboveRounded(
      r + AboveRounded(std::sqrt(AboveRounded(centre_err2 * 1.01))));
  return std::isfinite(*radius);
}

}  // namespace

bool BallRange(const QuadricPath& qp, int free_waypoint, const Vec3& a,
               double energy, double* lo, double* hi) {
  Vec3 c;
  double r;
  if (!a.allFinite() || !Ball(qp, free_waypoint, energy, &c, &r)) {
    return false;
  }
  // a.c with gamma_3 per term (one product, two sums), |a| rounded up.
  double dot = 0.0, dot_abs = 0.0, a2 = 0.0;
  for (int j = 0; j < 3; ++j) {
    dot += a[j] * c[j];
    dot_abs += std::abs(a[j] * c[j]);
    a2 += a[j] * a[j];
  }
  const double dot_err =
      AboveRounded(Gamma(4) * 1.01 * dot_abs + 3 * kUnderflowAllowance);
  const double a_norm =
      AboveRounded(std::sqrt(AboveRounded(a2 * (1.0 + Gamma(4)))));
  const double reach = AboveRounded(a_norm * r);
  *lo = BelowRounded(BelowRounded(dot - dot_err) - reach);
  *hi = AboveRounded(AboveRounded(dot + dot_err) + reach);
  return std::isfinite(*lo) && std::isfinite(*hi);
}

namespace {

// True if the ball about c of radius r misses q's constraint set.
bool MissesBall(const QuadricCoefficients& q, bool on_surface, const Vec3& c,
                double r) {
  // F(c + d) = F(c) + grad F(c).d + d^T A d >= F(c) - |grad F(c)| r +
  // min(0, lambda_min(A)) r^2, lambda_min bounded by Gershgorin.
  double f = q.c, fa = std::abs(q.c);
  double grad2 = 0.0;
  double low_eig = 0.0, high_eig = 0.0;
  for (int j = 0; j < 3; ++j) {
    double g = q.b[j], ga = std::abs(q.b[j]);
    double off = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double t = q.A(j, k) * c[j] * c[k];
      f += t;
      fa += std::abs(t);
      const double u = 2.0 * q.A(j, k) * c[k];
      g += u;
      ga += std::abs(u);
      if (k != j) off += std::abs(q.A(j, k));
    }
    const double t = q.b[j] * c[j];
    f += t;
    fa += std::abs(t);
    // |exact component| <= |g| + gamma_8 ga (2 products, 4 sums).
    const double gu = AboveRounded(std::abs(g) + Gamma(8) * 1.01 * ga);
    // A zero component leaves gu at two subnormal steps, whose square
    // takes the slow subnormal path: 1e-300 bounds the square of anything
    // below 1e-150 and rounds away against F's magnitude.
    grad2 += gu < 1e-150 ? 1e-300 : gu * gu;
    // A row with no off-diagonal entry (off is then exactly 0) has its disc
    // at A_jj exactly: no rounding step, and no subnormal products below.
    const double disc = off == 0.0 ? 0.0 : AboveRounded(off * 1.01);
    low_eig = std::min(
        low_eig, disc == 0.0 ? q.A(j, j) : BelowRounded(q.A(j, j) - disc));
    high_eig = std::max(
        high_eig, disc == 0.0 ? q.A(j, j) : AboveRounded(q.A(j, j) + disc));
  }
  // F(c): at most 2 products and 13 sums per term.
  const double f_err =
      AboveRounded(Gamma(16) * 1.01 * fa + kUnderflowAllowance);
  const double grad_norm =
      AboveRounded(std::sqrt(AboveRounded(grad2 * (1.0 + Gamma(4)))));
  const double r2 = AboveRounded(r * r);
  const double linear = AboveRounded(grad_norm * r);
  // A zero curvature term is exact (and stays off the subnormals).
  const double concave = low_eig == 0.0 ? 0.0 : AboveRounded(-low_eig * r2);
  const double convex = high_eig == 0.0 ? 0.0 : AboveRounded(high_eig * r2);
  const double low =
      BelowRounded(BelowRounded(BelowRounded(f - f_err) - linear) - concave);
  if (low > 0.0) return true;
  if (!on_surface) return false;
  const double high =
      AboveRounded(AboveRounded(AboveRounded(f + f_err) + linear) + convex);
  return high < 0.0;
}

}  // namespace

bool BallExcludes(const QuadricPath& qp, int free_waypoint, int face,
                  double energy) {
  if (face < 0 || face >= static_cast<int>(qp.faces.size())) return false;
  Vec3 c;
  double r;
  if (!Ball(qp, free_waypoint, energy, &c, &r)) return false;
  return MissesBall(qp.faces[face], qp.on_surface, c, r);
}

bool BallExcludesOtherFaces(const QuadricPath& qp, const Assignment& sigma,
                            double energy) {
  if (static_cast<int>(sigma.size()) != qp.num_free) return false;
  const int faces = static_cast<int>(qp.faces.size());
  for (int i = 0; i < qp.num_free; ++i) {
    if (faces == 1 && sigma[i] == 0) continue;  // no other face
    Vec3 c;
    double r;
    if (!Ball(qp, i, energy, &c, &r)) return false;
    for (int m = 0; m < faces; ++m) {
      if (m != sigma[i] && !MissesBall(qp.faces[m], qp.on_surface, c, r)) {
        return false;
      }
    }
  }
  return true;
}

}  // namespace bladepath::certify
