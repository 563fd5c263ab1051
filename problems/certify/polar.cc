#include "problems/certify/polar.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "problems/certify/ball.h"
#include "problems/certify/rounding.h"

namespace bladepath::certify {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// M_PI is below pi; the next double is above it.
const double kPiHi = NextUp(M_PI);
// atan2 errs by at most a few ulps of its result (|result| <= pi): 8 ulps
// of 4 for each angle, their difference and the shift by 2 M_PI.
constexpr double kAngleAllowance = 2e-14;

// A lower bound on sqrt(x^2 + y^2).
double RadiusBelow(double x, double y) {
  const double s = BelowRounded((x * x + y * y) * (1.0 - Gamma(4)));
  return s > 0.0 ? BelowRounded(std::sqrt(s)) : 0.0;
}

// min over delta in [-pi, pi] of c (1 - cos delta) - nu delta, as computed
// (for choosing nu): at asin(nu / c) where |nu| <= c, else at an end.
double InnerMin(double c, double nu) {
  const double at_end = 2.0 * c - std::abs(nu) * M_PI;
  if (!(std::abs(nu) <= c) || c == 0.0) return at_end;
  const double root = std::sqrt(std::max(0.0, c * c - nu * nu));
  const double inner = nu * nu / (c + root) - nu * std::asin(nu / c);
  return std::min(inner, at_end);
}

// The same, a guaranteed lower bound. At the interior minimum the value is
// nu^2 / (c + sqrt(c^2 - nu^2)) - nu asin(nu / c), written without the
// cancellation of c - sqrt(c^2 - nu^2).
double InnerMinBelow(double c, double nu) {
  const double a = std::abs(nu);
  const double at_end = BelowRounded(2.0 * c - AboveRounded(a * kPiHi));
  if (!(a <= c) || c == 0.0) return at_end;
  const double nn_lo = BelowRounded(a * a);
  const double under = std::max(0.0, AboveRounded(AboveRounded(c * c) - nn_lo));
  const double denom = AboveRounded(c + AboveRounded(std::sqrt(under)));
  const double t1 = BelowRounded(nn_lo / denom);
  const double q = std::min(1.0, AboveRounded(a / c));
  // asin within a few ulps; asin(1) = pi / 2.
  const double as =
      q == 1.0 ? kPiHi / 2.0 : AboveRounded(std::asin(q) * (1.0 + Gamma(8)));
  const double t2 = AboveRounded(a * as);
  return std::min(BelowRounded(t1 - t2), at_end);
}

// The dual in the angle sum theta at nu, as computed. A run of equal c
// (PolarBound's steps along the cylinder, one term each) takes one inner
// minimum: the same terms, summed in the same order.
double Dual(const AngularSteps& s, double nu, double theta) {
  double d = nu * theta;
  double c = std::numeric_limits<double>::quiet_NaN(), inner = 0.0;
  for (size_t g = 0; g < s.c.size(); ++g) {
    if (!(s.c[g] == c)) inner = InnerMin(c = s.c[g], nu);
    d += s.count[g] * inner;
  }
  return d;
}

// nu * theta + sum InnerMinBelow: a lower bound on sum c_i (1 - cos delta_i)
// over deltas summing to any angle on theta's side of it (theta a lower
// end where nu >= 0, an upper end where nu <= 0).
double DualBelow(const AngularSteps& s, double nu, double theta) {
  double sum = 0.0;
  double abs_sum = 0.0;
  double steps = 0.0;
  double c = std::numeric_limits<double>::quiet_NaN(), h = 0.0;
  for (size_t g = 0; g < s.c.size(); ++g) {
    if (!(s.c[g] == c)) h = InnerMinBelow(c = s.c[g], nu);
    sum += s.count[g] * h;
    abs_sum += s.count[g] * std::abs(h);
    steps += s.count[g];
  }
  const double k = 2.0 * steps + 2.0;
  const double sum_lo = BelowRounded(sum - AboveRounded(Gamma(k) * abs_sum));
  return BelowRounded(sum_lo + BelowRounded(nu * theta));
}

// The nu in [lo, hi] (lo >= 0 or hi <= 0) that maximises the concave
// dual, by golden sections; any nu gives a valid bound.
double BestNu(const AngularSteps& s, double theta, double lo, double hi) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo, b = hi;
  double x1 = b - g * (b - a), x2 = a + g * (b - a);
  double f1 = Dual(s, x1, theta), f2 = Dual(s, x2, theta);
  for (int it = 0; it < 80 && b - a > 1e-15 * (hi - lo); ++it) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + g * (b - a);
      f2 = Dual(s, x2, theta);
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - g * (b - a);
      f1 = Dual(s, x1, theta);
    }
  }
  return f1 > f2 ? x1 : x2;
}

}  // namespace

// The goal's angle about the z axis less the start's, in [0, 2 pi) (at the
// origin atan2 gives 0).
double TurnToGoal(const QuadricPath& qp) {
  double theta = std::atan2(qp.goal.y(), qp.goal.x()) -
                 std::atan2(qp.start.y(), qp.start.x());
  if (theta < 0.0) theta += 2.0 * M_PI;
  return theta;
}

bool IsCircularCylinder(const QuadricCoefficients& q) {
  const double k = -q.A(0, 0);
  if (!(k > 0.0 && q.A(1, 1) == -k && q.A(2, 2) == 0.0 && q.b.isZero(0.0) &&
        q.c > 0.0 && std::isfinite(q.c / k))) {
    return false;
  }
  for (int r = 0; r < 3; ++r) {
    for (int s = 0; s < 3; ++s) {
      if (r != s && q.A(r, s) != 0.0) return false;
    }
  }
  return true;
}

int CircularCylinderFace(const QuadricPath& qp) {
  for (size_t f = 0; f < qp.faces.size(); ++f) {
    if (IsCircularCylinder(qp.faces[f])) return static_cast<int>(f);
  }
  return -1;
}

PolarRadii RadiiBelow(const QuadricPath& qp, int face) {
  const QuadricCoefficients& q = qp.faces[face];
  const double r2 = BelowRounded(q.c / -q.A(0, 0));
  return {RadiusBelow(qp.start.x(), qp.start.y()),
          RadiusBelow(qp.goal.x(), qp.goal.y()),
          r2 > 0.0 ? BelowRounded(std::sqrt(r2)) : 0.0};
}

double AngularBound(const QuadricPath& qp, const AngularSteps& steps) {
  const double c_max = *std::max_element(steps.c.begin(), steps.c.end());
  // The windings are the turn to the goal and those 2 pi apart (at the
  // origin c is 0, so its angle does not matter).
  const double theta = TurnToGoal(qp);
  const double pos_lo = BelowRounded(theta - kAngleAllowance);
  const double neg_hi =
      AboveRounded(AboveRounded(theta + kAngleAllowance) - 2.0 * M_PI);
  const double nu_pos = BestNu(steps, pos_lo, 0.0, c_max);
  const double nu_neg = BestNu(steps, neg_hi, -c_max, 0.0);
  return std::min(DualBelow(steps, nu_pos, pos_lo),
                  DualBelow(steps, nu_neg, neg_hi));
}

double AxialBound(const QuadricPath& qp) {
  // sum dz_i^2 >= dz^2 / n (Cauchy-Schwarz).
  const double dz = BelowRounded(std::abs(qp.goal.z() - qp.start.z()));
  return dz > 0.0 ? BelowRounded(BelowRounded(dz * dz) / (qp.num_free + 1))
                  : 0.0;
}

double PolarBound(const QuadricPath& qp, int face) {
  if (face < 0 || face >= static_cast<int>(qp.faces.size()) ||
      !IsCircularCylinder(qp.faces[face])) {
    return -kInf;
  }
  const PolarRadii radii = RadiiBelow(qp, face);
  const int n = qp.num_free + 1;  // segments
  std::vector<double> rho(n + 1, radii.cylinder);
  rho[0] = radii.start;
  rho[n] = radii.goal;
  AngularSteps steps;
  for (int i = 0; i < n; ++i) {
    steps.c.push_back(BelowRounded(2.0 * rho[i] * rho[i + 1]));
    steps.count.push_back(1.0);
  }
  return BelowRounded(AngularBound(qp, steps) + AxialBound(qp));
}

Path PolarPath(const QuadricPath& qp, int face, bool positive) {
  const QuadricCoefficients& q = qp.faces[face];
  const double radius = std::sqrt(q.c / -q.A(0, 0));
  const int n = qp.num_free + 1;
  const double phi0 = std::atan2(qp.start.y(), qp.start.x());
  const double theta = TurnToGoal(qp) - (positive ? 0.0 : 2.0 * M_PI);
  Path path(n + 1, 3);
  path.row(0) = qp.start.transpose();
  path.row(n) = qp.goal.transpose();
  for (int i = 1; i < n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double phi = phi0 + t * theta;
    path.row(i) << radius * std::cos(phi), radius * std::sin(phi),
        qp.start.z() + t * (qp.goal.z() - qp.start.z());
  }
  return path;
}

int UncoveredWaypoint(const QuadricPath& qp, const Assignment& sigma, int face,
                      double energy) {
  const int faces = static_cast<int>(qp.faces.size());
  for (int i = 0; i < qp.num_free; ++i) {
    if (sigma[i] >= 0) continue;
    for (int f = 0; f < faces; ++f) {
      if (f != face && !BallExcludes(qp, i, f, energy)) return i;
    }
  }
  return -1;
}

}  // namespace bladepath::certify
