#include "problems/blade/blade_interp.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace bladepath {
namespace {

// Fritsch-Carlson slopes of one strictly increasing piece [lo, hi).
void PchipSlopes(const std::vector<double>& x, const std::vector<double>& y,
                 size_t lo, size_t hi, std::vector<double>* d) {
  const size_t n = hi - lo;
  if (n == 1) {
    (*d)[lo] = 0.0;
    return;
  }
  std::vector<double> h(n - 1), delta(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[lo + i + 1] - x[lo + i];
    delta[i] = (y[lo + i + 1] - y[lo + i]) / h[i];
  }
  if (n == 2) {
    (*d)[lo] = (*d)[lo + 1] = delta[0];
    return;
  }
  for (size_t i = 1; i + 1 < n; ++i) {
    if (delta[i - 1] * delta[i] <= 0.0) {
      (*d)[lo + i] = 0.0;
    } else {  // weighted harmonic mean
      const double w1 = 2.0 * h[i] + h[i - 1], w2 = h[i] + 2.0 * h[i - 1];
      (*d)[lo + i] = (w1 + w2) / (w1 / delta[i - 1] + w2 / delta[i]);
    }
  }
  // One-sided three-point ends, limited to keep monotonicity (scipy).
  auto end = [](double h0, double h1, double m0, double m1) {
    double e = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if (e * m0 <= 0.0) {
      e = 0.0;
    } else if (m0 * m1 <= 0.0 && std::abs(e) > 3.0 * std::abs(m0)) {
      e = 3.0 * m0;
    }
    return e;
  };
  (*d)[lo] = end(h[0], h[1], delta[0], delta[1]);
  (*d)[hi - 1] = end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
}

}  // namespace

Pchip::Pchip(const std::vector<double>& x, const std::vector<double>& y)
    : x_(x), y_(y), d_(x.size()) {
  if (x.empty() || x.size() != y.size()) {
    throw std::invalid_argument("needs as many values as grid points");
  }
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    if (!(x[i + 1] >= x[i])) {
      throw std::invalid_argument("grid must be non-decreasing");
    }
  }
  size_t lo = 0;
  for (size_t i = 1; i <= x.size(); ++i) {
    if (i == x.size() || x[i] == x[i - 1]) {
      PchipSlopes(x_, y_, lo, i, &d_);
      lo = i;
    }
  }
}

double Pchip::operator()(double t) const {
  if (t <= x_.front()) return y_.front();
  if (t >= x_.back()) return y_.back();
  // Last knot <= t, so a step takes its right-hand value.
  const size_t i = std::upper_bound(x_.begin(), x_.end(), t) - x_.begin() - 1;
  const double h = x_[i + 1] - x_[i];
  const double u = (t - x_[i]) / h;
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u),
               h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  return h00 * y_[i] + h10 * h * d_[i] + h01 * y_[i + 1] + h11 * h * d_[i + 1];
}

double Pchip::Slope(double t) const {
  if (x_.size() < 2 || t < x_.front() || t > x_.back()) return 0.0;
  const size_t i = t == x_.back() ? x_.size() - 2
                                  : std::upper_bound(x_.begin(), x_.end(), t) -
                                        x_.begin() - 1;
  const double h = x_[i + 1] - x_[i];
  if (!(h > 0.0)) return d_[i + 1];  // t on a step's last knot
  const double u = (t - x_[i]) / h;
  const double g00 = 6 * u * u - 6 * u, g10 = 3 * u * u - 4 * u + 1;
  const double g11 = 3 * u * u - 2 * u;
  return g00 * (y_[i] - y_[i + 1]) / h + g10 * d_[i] + g11 * d_[i + 1];
}

std::vector<double> NaturalSecondDerivatives(const std::vector<double>& x,
                                             const std::vector<double>& y) {
  const size_t n = x.size();
  std::vector<double> m(n, 0.0);
  if (n < 3) return m;
  // Thomas algorithm on the interior equations.
  std::vector<double> c(n, 0.0), r(n, 0.0);
  for (size_t i = 1; i + 1 < n; ++i) {
    const double h0 = x[i] - x[i - 1], h1 = x[i + 1] - x[i];
    const double a = h0 / 6.0, b = (h0 + h1) / 3.0, cc = h1 / 6.0;
    const double rhs = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
    const double denom = b - a * c[i - 1];
    c[i] = cc / denom;
    r[i] = (rhs - a * r[i - 1]) / denom;
  }
  for (size_t i = n - 2; i >= 1; --i) m[i] = r[i] - c[i] * m[i + 1];
  return m;
}

std::vector<double> NotAKnotSecondDerivatives(const std::vector<double>& x,
                                              const std::vector<double>& y) {
  const size_t n = x.size();
  std::vector<double> h(n - 1), delta(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[i + 1] - x[i];
    delta[i] = (y[i + 1] - y[i]) / h[i];
  }
  // Rows 1..n-2 of the usual system; the end conditions (m continuous in
  // slope at x_1 and x_{n-2}) eliminate m_0 and m_{n-1}:
  //   m_0 = (1 + r0) m_1 - r0 m_2,  r0 = h_0 / h_1, and mirrored at the end.
  // The reduced system stays diagonally dominant, so Thomas needs no pivots.
  const size_t rows = n - 2;
  std::vector<double> a(rows), b(rows), c(rows), r(rows);
  for (size_t i = 1; i + 1 < n; ++i) {
    a[i - 1] = h[i - 1] / 6.0;
    b[i - 1] = (h[i - 1] + h[i]) / 3.0;
    c[i - 1] = h[i] / 6.0;
    r[i - 1] = delta[i] - delta[i - 1];
  }
  const double r0 = h[0] / h[1], r1 = h[n - 2] / h[n - 3];
  b[0] += a[0] * (1.0 + r0);
  c[0] -= a[0] * r0;
  b[rows - 1] += c[rows - 1] * (1.0 + r1);
  a[rows - 1] -= c[rows - 1] * r1;
  for (size_t i = 1; i < rows; ++i) {
    const double w = a[i] / b[i - 1];
    b[i] -= w * c[i - 1];
    r[i] -= w * r[i - 1];
  }
  std::vector<double> m(n, 0.0);
  m[rows] = r[rows - 1] / b[rows - 1];
  for (size_t i = rows - 1; i >= 1; --i) {
    m[i] = (r[i - 1] - c[i - 1] * m[i + 1]) / b[i - 1];
  }
  m[0] = (1.0 + r0) * m[1] - r0 * m[2];
  m[n - 1] = (1.0 + r1) * m[n - 2] - r1 * m[n - 3];
  return m;
}

CubicSpline::CubicSpline(const std::vector<double>& x,
                         const std::vector<double>& y)
    : x_(x), y_(y), m_(x.size(), 0.0) {
  if (x.empty() || x.size() != y.size()) {
    throw std::invalid_argument("needs as many values as grid points");
  }
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    if (!(x[i + 1] > x[i])) {
      throw std::invalid_argument("grid must be strictly increasing");
    }
  }
  if (x.size() >= 4) {
    m_ = NotAKnotSecondDerivatives(x, y);
  } else if (x.size() == 3) {  // the parabola: one constant m
    const double d0 = (y[1] - y[0]) / (x[1] - x[0]);
    const double d1 = (y[2] - y[1]) / (x[2] - x[1]);
    m_.assign(3, 2.0 * (d1 - d0) / (x[2] - x[0]));
  }
}

Sample1d CubicSpline::Eval(double t) const {
  if (x_.size() == 1) return {y_[0], 0.0, 0.0};
  if (t <= x_.front()) return {y_.front(), 0.0, 0.0};
  if (t >= x_.back()) return {y_.back(), 0.0, 0.0};
  const size_t i = std::upper_bound(x_.begin(), x_.end(), t) - x_.begin() - 1;
  return CubicOnInterval(x_[i], x_[i + 1] - x_[i], y_[i], y_[i + 1], m_[i],
                         m_[i + 1], t);
}

double CubicSpline::operator()(double t) const { return Eval(t).v; }

namespace {

// Interior second derivatives gamma of the smoothing spline for weight
// lambda: (R + lambda Q^T Q) gamma = Q^T y (Green and Silverman's notation;
// pentadiagonal, symmetric positive definite, so banded LDL^T), and the
// residuals lambda Q gamma.
void SmoothingSolve(const std::vector<double>& h, const std::vector<double>& y,
                    double lambda, std::vector<double>* gamma,
                    std::vector<double>* residual) {
  const size_t n = y.size(), N = n - 2;
  // Q's column i (knot j = i + 1) has a, b, c in rows j - 1, j, j + 1.
  auto qa = [&](size_t j) { return 1.0 / h[j - 1]; };
  auto qc = [&](size_t j) { return 1.0 / h[j]; };
  auto qb = [&](size_t j) { return -qa(j) - qc(j); };
  std::vector<double> d0(N), d1(N, 0.0), d2(N, 0.0), rhs(N);
  for (size_t i = 0; i < N; ++i) {
    const size_t j = i + 1;
    d0[i] = (h[j - 1] + h[j]) / 3.0 +
            lambda * (qa(j) * qa(j) + qb(j) * qb(j) + qc(j) * qc(j));
    if (i + 1 < N) {
      d1[i] = h[j] / 6.0 + lambda * (qb(j) * qa(j + 1) + qc(j) * qb(j + 1));
    }
    if (i + 2 < N) d2[i] = lambda * qc(j) * qa(j + 2);
    rhs[i] = qa(j) * y[j - 1] + qb(j) * y[j] + qc(j) * y[j + 1];
  }
  std::vector<double> D(N), l1(N, 0.0), l2(N, 0.0);
  for (size_t i = 0; i < N; ++i) {
    double d = d0[i];
    if (i >= 1) d -= l1[i - 1] * l1[i - 1] * D[i - 1];
    if (i >= 2) d -= l2[i - 2] * l2[i - 2] * D[i - 2];
    D[i] = d;
    double e = d1[i];
    if (i >= 1) e -= l2[i - 1] * D[i - 1] * l1[i - 1];
    l1[i] = e / d;
    l2[i] = d2[i] / d;
  }
  for (size_t i = 0; i < N; ++i) {
    if (i >= 1) rhs[i] -= l1[i - 1] * rhs[i - 1];
    if (i >= 2) rhs[i] -= l2[i - 2] * rhs[i - 2];
  }
  for (size_t i = 0; i < N; ++i) rhs[i] /= D[i];
  for (size_t i = N; i-- > 0;) {
    if (i + 1 < N) rhs[i] -= l1[i] * rhs[i + 1];
    if (i + 2 < N) rhs[i] -= l2[i] * rhs[i + 2];
  }
  *gamma = rhs;
  residual->assign(n, 0.0);
  for (size_t i = 0; i < N; ++i) {
    const size_t j = i + 1;
    (*residual)[j - 1] += lambda * qa(j) * rhs[i];
    (*residual)[j] += lambda * qb(j) * rhs[i];
    (*residual)[j + 1] += lambda * qc(j) * rhs[i];
  }
}

}  // namespace

CubicSpline CubicSpline::Smoothing(const std::vector<double>& x,
                                   const std::vector<double>& y, double bound) {
  return Smoothing(x, y, std::vector<double>(x.size(), bound));
}

CubicSpline CubicSpline::Smoothing(const std::vector<double>& x,
                                   const std::vector<double>& y,
                                   const std::vector<double>& bounds) {
  CubicSpline s(x, y);  // checks the knots
  const size_t n = x.size();
  const bool positive =
      bounds.size() == n && std::all_of(bounds.begin(), bounds.end(),
                                        [](double b) { return b > 0.0; });
  if (!positive || n < 4) return s;
  std::vector<double> h(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) h[i] = x[i + 1] - x[i];
  // The residuals grow with lambda: bisection in log lambda for the
  // smoothest spline within every bound (64 steps).
  std::vector<double> gamma, r;
  auto within = [&](double log_lambda) {
    SmoothingSolve(h, y, std::exp(log_lambda), &gamma, &r);
    for (size_t i = 0; i < n; ++i) {
      if (!(std::abs(r[i]) <= bounds[i])) return false;
    }
    return true;
  };
  double lo = -80.0, hi = 40.0;
  if (within(hi)) lo = hi;  // even the straight line is within
  for (int it = 0; it < 64 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (within(mid) ? lo : hi) = mid;
  }
  within(lo);
  for (size_t i = 0; i < n; ++i) s.y_[i] = y[i] - r[i];
  s.m_.assign(n, 0.0);
  for (size_t i = 0; i + 2 < n; ++i) s.m_[i + 1] = gamma[i];
  return s;
}

namespace {

// The Thomas algorithm for a tridiagonal system with main diagonal `diag`
// and every off-diagonal entry `a`.
std::vector<double> SolveTridiagonal(const std::vector<double>& diag, double a,
                                     std::vector<double> d) {
  const int n = static_cast<int>(diag.size());
  std::vector<double> c(n), x(n);
  c[0] = a / diag[0];
  d[0] /= diag[0];
  for (int i = 1; i < n; ++i) {
    const double denom = diag[i] - a * c[i - 1];
    c[i] = a / denom;
    d[i] = (d[i] - a * d[i - 1]) / denom;
  }
  x[n - 1] = d[n - 1];
  for (int i = n - 2; i >= 0; --i) x[i] = d[i] - c[i] * x[i + 1];
  return x;
}

}  // namespace

std::vector<double> PeriodicSecondDerivatives(const std::vector<double>& y,
                                              double h) {
  // h/6 m_{k-1} + 2h/3 m_k + h/6 m_{k+1} = (y_{k+1} - 2 y_k + y_{k-1}) / h,
  // cyclic: Sherman-Morrison on the Thomas solve.
  const int n = static_cast<int>(y.size());
  std::vector<double> rhs(n), m(n);
  for (int k = 0; k < n; ++k) {
    rhs[k] = (y[(k + 1) % n] - 2.0 * y[k] + y[(k + n - 1) % n]) / h;
  }
  const double a = h / 6.0, b = 2.0 * h / 3.0;
  // A = T + u v^T with u = (gamma, 0.., a), v = (1, 0.., a / gamma).
  const double gamma = -b;
  std::vector<double> diag(n, b);
  diag[0] = b - gamma;
  diag[n - 1] = b - a * a / gamma;
  const std::vector<double> x = SolveTridiagonal(diag, a, rhs);
  std::vector<double> u(n, 0.0);
  u[0] = gamma;
  u[n - 1] = a;
  const std::vector<double> z = SolveTridiagonal(diag, a, u);
  const double vx = x[0] + a / gamma * x[n - 1];
  const double vz = z[0] + a / gamma * z[n - 1];
  const double f = vx / (1.0 + vz);
  for (int k = 0; k < n; ++k) m[k] = x[k] - f * z[k];
  return m;
}

std::vector<double> ClampedSecondDerivatives(const std::vector<double>& y,
                                             double h, double d0, double d1) {
  // Row 0: h/3 m_0 + h/6 m_1 = (y_1 - y_0) / h - d0; rows 1..n-2 as in the
  // periodic solve; row n-1 mirrors row 0 with d1. Diagonally dominant.
  const int n = static_cast<int>(y.size());
  std::vector<double> m(n, 0.0);
  if (n < 2) return m;
  const double a = h / 6.0, b = 2.0 * h / 3.0;
  std::vector<double> diag(n, b), rhs(n);
  diag[0] = diag[n - 1] = h / 3.0;
  rhs[0] = (y[1] - y[0]) / h - d0;
  rhs[n - 1] = d1 - (y[n - 1] - y[n - 2]) / h;
  for (int k = 1; k + 1 < n; ++k) {
    rhs[k] = (y[k + 1] - 2.0 * y[k] + y[k - 1]) / h;
  }
  return SolveTridiagonal(diag, a, std::move(rhs));
}

NaturalSpline::NaturalSpline(const std::vector<double>& x,
                             const std::vector<double>& y)
    : x_(x), y_(y), m_(NaturalSecondDerivatives(x, y)) {
  if (x.size() > 1) inv_mean_h_ = (x.size() - 1) / (x.back() - x.front());
}

Sample1d NaturalSpline::Eval(double t) const {
  const size_t n = x_.size();
  if (n == 1) return {y_[0], 0.0, 0.0};
  size_t i;
  if (t <= x_.front()) {
    i = 0;
  } else if (t >= x_.back()) {
    i = n - 2;
  } else {
    // The last knot <= t: guessed as on an even grid, searched if wrong.
    const double guess = (t - x_.front()) * inv_mean_h_;
    i = guess < double(n - 2) ? static_cast<size_t>(guess) : n - 2;
    if (!(x_[i] <= t && t < x_[i + 1])) {
      i = std::upper_bound(x_.begin(), x_.end(), t) - x_.begin() - 1;
    }
  }
  const double h = x_[i + 1] - x_[i];
  if (t < x_.front() || t > x_.back()) {  // linear beyond the ends
    const size_t e = t < x_.front() ? 0 : n - 1;
    const Sample1d at =
        CubicOnInterval(x_[i], h, y_[i], y_[i + 1], m_[i], m_[i + 1], x_[e]);
    return {at.v + at.d1 * (t - x_[e]), at.d1, 0.0};
  }
  return CubicOnInterval(x_[i], h, y_[i], y_[i + 1], m_[i], m_[i + 1], t);
}

}  // namespace bladepath
