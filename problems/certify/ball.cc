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

bool BallExcludes(const QuadricPath& qp, int free_waypoint, int face,
                  double energy) {
  if (face < 0 || face >= static_cast<int>(qp.faces.size())) return false;
  const QuadricCoefficients& q = qp.faces[face];
  Vec3 c;
  double r;
  if (!Ball(qp, free_waypoint, energy, &c, &r)) return false;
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
    grad2 += gu * gu;
    low_eig =
        std::min(low_eig, BelowRounded(q.A(j, j) - AboveRounded(off * 1.01)));
    high_eig =
        std::max(high_eig, AboveRounded(q.A(j, j) + AboveRounded(off * 1.01)));
  }
  // F(c): at most 2 products and 13 sums per term.
  const double f_err =
      AboveRounded(Gamma(16) * 1.01 * fa + kUnderflowAllowance);
  const double grad_norm =
      AboveRounded(std::sqrt(AboveRounded(grad2 * (1.0 + Gamma(4)))));
  const double r2 = AboveRounded(r * r);
  const double linear = AboveRounded(grad_norm * r);
  const double low =
      BelowRounded(BelowRounded(BelowRounded(f - f_err) - linear) -
                   AboveRounded(-low_eig * r2));
  if (low > 0.0) return true;
  if (!qp.on_surface) return false;
  const double high =
      AboveRounded(AboveRounded(AboveRounded(f + f_err) + linear) +
                   AboveRounded(high_eig * r2));
  return high < 0.0;
}

}  // namespace bladepath::certify
