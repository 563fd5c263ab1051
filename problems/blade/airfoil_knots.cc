#include "problems/blade/airfoil_knots.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>

#include "problems/blade/blade_interp.h"
#include "problems/types.h"

namespace bladepath {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Harmonics of the Fourier series under a round section's radius.
constexpr size_t kHarmonics = 8;

// The t in [lo, hi] where the spline x(t) (one cubic on [lo, hi]) equals
// `target`, given that x(lo) - target and x(hi) - target differ in sign:
// Newton safeguarded by bisection.
double Solve(const CubicSpline& x, double lo, double hi, double target) {
  double f_lo = x(lo) - target;
  double t = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    const Sample1d s = x.Eval(t);
    const double f = s.v - target;
    if (f == 0.0) break;
    if ((f < 0.0) == (f_lo < 0.0)) {
      lo = t;
      f_lo = f;
    } else {
      hi = t;
    }
    double next = s.d1 != 0.0 ? t - f / s.d1 : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - t) <= 1e-16 * (1.0 + std::abs(t)) ||
                      hi - lo <= 1e-16 * (1.0 + std::abs(t));
    t = next;
    if (done) break;
  }
  return t;
}

// The least x of the spline round point `le` (its neighbours' interval).
double Nose(const CubicSpline& x, const std::vector<double>& t, size_t le,
            double* t_nose) {
  double lo = t[le > 0 ? le - 1 : 0], hi = t[std::min(le + 1, t.size() - 1)];
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double t1 = hi - g * (hi - lo), t2 = lo + g * (hi - lo);
  double f1 = x(t1), f2 = x(t2);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * (1.0 + hi); ++it) {
    if (f1 <= f2) {
      hi = t2, t2 = t1, f2 = f1, t1 = hi - g * (hi - lo), f1 = x(t1);
    } else {
      lo = t1, t1 = t2, f1 = f2, t2 = lo + g * (hi - lo), f2 = x(t2);
    }
  }
  *t_nose = 0.5 * (lo + hi);
  const double v = x(*t_nose);
  if (x(t[le]) <= v) *t_nose = t[le];
  return std::min(v, x(t[le]));
}

// The spacing q of the decimal grid every value lies on (1e-4 for
// coordinates printed with four decimals), 0 if finer than 1e-9.
double Resolution(const std::vector<double>& v) {
  double scale = 1.0;
  for (int d = 0; d <= 9; ++d, scale *= 10.0) {
    const bool on_grid = std::all_of(v.begin(), v.end(), [&](double a) {
      const double u = a * scale;
      return std::abs(u - std::round(u)) <= 1e-6;
    });
    if (on_grid) return 1.0 / scale;
  }
  return 0.0;
}

// x(t), y(t) through a closed outline, its ends wrapped round so that the
// splines' end conditions fall outside it.
OutlineCurve Wrapped(const std::vector<double>& t, const std::vector<double>& x,
                     const std::vector<double>& y, double sx, double sy) {
  const size_t n = t.size();
  const size_t wrap = std::min<size_t>(n / 2 - 1, 24);
  const double period = t.back() - t.front();
  std::vector<double> tw, xw, yw;
  for (size_t i = n - 1 - wrap; i < n - 1; ++i) {
    tw.push_back(t[i] - period), xw.push_back(x[i]), yw.push_back(y[i]);
  }
  for (size_t i = 0; i < n; ++i) {
    tw.push_back(t[i]), xw.push_back(x[i]), yw.push_back(y[i]);
  }
  for (size_t i = 1; i <= wrap; ++i) {
    tw.push_back(t[i] + period), xw.push_back(x[i]), yw.push_back(y[i]);
  }
  return {CubicSpline::Smoothing(tw, xw, sx),
          CubicSpline::Smoothing(tw, yw, sy), t, x};
}

// A smooth closed outline with rounded coordinates that is star-shaped about
// its centroid (a round root section) smoothed as its radius r(theta) about
// the centroid: a circle's r is constant, so the smoothing spends none of
// the rounding on the shape itself (x(t) and y(t) of a circle are sines,
// whose fourth derivatives a smoothing spline in t must keep). Each radius
// may move by its point's rounding box seen along the ray, sx |cos| +
// sy |sin|. The smoothed points are then interpolated in their own polyline
// arc length. False (nothing done) unless star-shaped and rounded.
bool PolarSmoothed(const std::vector<double>& t, const std::vector<double>& x,
                   const std::vector<double>& y, double sx, double sy,
                   OutlineCurve* out) {
  const size_t n = t.size();
  if (!(sx > 0.0 && sy > 0.0)) return false;
  double area = 0.0, cx = 0.0, cy = 0.0;
  for (size_t i = 0; i + 1 < n; ++i) {
    const double w = x[i] * y[i + 1] - x[i + 1] * y[i];
    area += w;
    cx += (x[i] + x[i + 1]) * w;
    cy += (y[i] + y[i + 1]) * w;
  }
  if (area == 0.0) return false;
  cx /= 3.0 * area;
  cy /= 3.0 * area;
  // Angles unwrapped along the outline; the radius is a function of the
  // angle only if they turn one way, once round.
  const double sign = area > 0.0 ? 1.0 : -1.0;
  std::vector<double> theta(n), r(n), bound(n);
  for (size_t i = 0; i < n; ++i) {
    const double a = sign * std::atan2(y[i] - cy, x[i] - cx);
    theta[i] = a;
    if (i > 0) {
      theta[i] += 2.0 * kPi * std::round((theta[i - 1] - a) / (2.0 * kPi));
      if (!(theta[i] > theta[i - 1])) return false;
    }
    r[i] = std::hypot(x[i] - cx, y[i] - cy);
    bound[i] = sx * std::abs(std::cos(a)) + sy * std::abs(std::sin(a));
  }
  if (std::abs(theta[n - 1] - theta[0] - 2.0 * kPi) > 1e-9) return false;
  // A least-squares Fourier series of r(theta) carries the shape (an
  // ellipse's r is mostly its first even harmonics); the smoothing spline
  // then only takes up what it leaves, so it spends its rounding budget on
  // noise, not on the shape's own fourth derivative.
  const int harmonics =
      static_cast<int>(std::min<size_t>(kHarmonics, (n - 1) / 8));
  auto basis = [&](double a) {
    Eigen::VectorXd row(2 * harmonics + 1);
    row(0) = 1.0;
    for (int k = 1; k <= harmonics; ++k) {
      row(2 * k - 1) = std::cos(k * a);
      row(2 * k) = std::sin(k * a);
    }
    return row;
  };
  Eigen::MatrixXd A(n - 1, 2 * harmonics + 1);
  Eigen::VectorXd b(n - 1);
  for (size_t i = 0; i + 1 < n; ++i) {
    A.row(i) = basis(theta[i]).transpose();
    b(i) = r[i];
  }
  const Eigen::VectorXd coef = A.colPivHouseholderQr().solve(b);
  std::vector<double> base(n), rest(n);
  for (size_t i = 0; i < n; ++i) {
    base[i] = basis(theta[i]).dot(coef);
    rest[i] = r[i] - base[i];
  }
  // Periodic in theta: a few points of each end wrapped round the other.
  const size_t wrap = std::min<size_t>(n / 2 - 1, 24);
  std::vector<double> tw, rw, bw;
  for (size_t i = n - 1 - wrap; i < n - 1; ++i) {
    tw.push_back(theta[i] - 2.0 * kPi), rw.push_back(rest[i]);
    bw.push_back(bound[i]);
  }
  for (size_t i = 0; i < n; ++i) {
    tw.push_back(theta[i]), rw.push_back(rest[i]), bw.push_back(bound[i]);
  }
  for (size_t i = 1; i <= wrap; ++i) {
    tw.push_back(theta[i] + 2.0 * kPi), rw.push_back(rest[i]);
    bw.push_back(bound[i]);
  }
  const CubicSpline smooth = CubicSpline::Smoothing(tw, rw, bw);
  std::vector<double> xs(n), ys(n);
  for (size_t i = 0; i < n; ++i) {
    const double ri =
        i + 1 < n ? base[i] + smooth(theta[i]) : base[0] + smooth(theta[0]);
    xs[i] = cx + ri * std::cos(sign * theta[i]);
    ys[i] = cy + ri * std::sin(sign * theta[i]);
  }
  xs[n - 1] = xs[0], ys[n - 1] = ys[0];
  // Their polyline arc length, on the caller's [t_0, t_n-1].
  std::vector<double> ts(n, 0.0);
  for (size_t i = 1; i < n; ++i) {
    ts[i] = ts[i - 1] + std::hypot(xs[i] - xs[i - 1], ys[i] - ys[i - 1]);
  }
  const double scale = (t.back() - t.front()) / ts.back();
  for (size_t i = 0; i < n; ++i) ts[i] = t.front() + scale * ts[i];
  ts[n - 1] = t.back();
  *out = Wrapped(ts, xs, ys, 0.0, 0.0);
  return true;
}

}  // namespace

OutlineCurve OutlineOf(const std::vector<double>& t,
                       const std::vector<double>& x,
                       const std::vector<double>& y) {
  // Values rounded to q are off by up to q / 2.
  const double sx = 0.5 * Resolution(x), sy = 0.5 * Resolution(y);
  const size_t n = t.size();
  // A closed outline whose two ends leave the trailing edge in one
  // direction (within 30 degrees: a circle, not a sharp trailing edge) is
  // one smooth curve: it is splined with a few points of each end wrapped
  // round the other, so that the spline's end conditions fall outside it.
  const bool closed = n >= 8 && x.front() == x.back() && y.front() == y.back();
  bool smooth = false;
  if (closed) {
    const double ax = x[1] - x[0], ay = y[1] - y[0];
    const double bx = x[n - 1] - x[n - 2], by = y[n - 1] - y[n - 2];
    smooth = ax * bx + ay * by >
             std::cos(kPi / 6.0) * std::hypot(ax, ay) * std::hypot(bx, by);
  }
  if (!smooth) {
    return {CubicSpline::Smoothing(t, x, sx), CubicSpline::Smoothing(t, y, sy),
            t, x};
  }
  OutlineCurve polar;
  if (PolarSmoothed(t, x, y, sx, sy, &polar)) return polar;
  return Wrapped(t, x, y, sx, sy);
}

std::vector<double> AirfoilAtKnots(const AirfoilShape& a, int knots,
                                   const std::string& field) {
  const size_t n = a.x.size();
  if (n < 5 || a.y.size() != n) {
    throw InputError(field, "needs at least 5 points with as many x as y");
  }
  size_t le = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(a.x[i]) || !std::isfinite(a.y[i])) {
      throw InputError(field, "coordinates must be finite numbers");
    }
    if (a.x[i] < a.x[le]) le = i;
  }
  // Polyline arc length; exact repeats dropped. Each side a graph over x.
  std::vector<double> t, x, y;
  size_t le_kept = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!x.empty()) {
      if (a.x[i] == x.back() && a.y[i] == y.back()) continue;
      const bool fine = i <= le ? a.x[i] < x.back() : a.x[i] > x.back();
      if (!fine) {
        throw InputError(field,
                         "x must decrease from the trailing edge to the "
                         "leading edge and increase back (point " +
                             std::to_string(i) + ")");
      }
      t.push_back(t.back() + std::hypot(a.x[i] - x.back(), a.y[i] - y.back()));
    } else {
      t.push_back(0.0);
    }
    if (i == le) le_kept = x.size();
    x.push_back(a.x[i]);
    y.push_back(a.y[i]);
  }
  const OutlineCurve curve = OutlineOf(t, x, y);
  const CubicSpline &sx = curve.x, &sy = curve.y;
  t = curve.t;
  x = curve.x_at;
  double t_nose = t[le_kept];
  const double x0 = Nose(sx, t, le_kept, &t_nose);
  // Each side's breakpoints from the nose outwards (x increasing along
  // them): the nose, then the points of that side.
  std::vector<double> side_t[2], side_x[2];
  for (int side = 0; side < 2; ++side) {
    side_t[side].push_back(t_nose);
    side_x[side].push_back(x0);
  }
  for (size_t j = le_kept + 1; j-- > 0;) {
    if (t[j] < t_nose) side_t[0].push_back(t[j]), side_x[0].push_back(x[j]);
  }
  for (size_t j = le_kept; j < x.size(); ++j) {
    if (t[j] > t_nose) side_t[1].push_back(t[j]), side_x[1].push_back(x[j]);
  }
  std::vector<double> out(knots + 1);
  out[0] = sy(t.front());
  out[knots] = sy(t.back());
  // A sharp trailing edge given as one point stays one point: smoothed, its
  // two ends move apart by up to the rounding (and may cross), so both take
  // their mean, which is within the rounding of the given point.
  if (a.x.front() == a.x.back() && a.y.front() == a.y.back()) {
    out[0] = out[knots] = 0.5 * (out[0] + out[knots]);
  }
  for (int k = 1; k < knots; ++k) {
    if (2 * k == knots) {
      out[k] = sy(t_nose);
      continue;
    }
    // The knot's x in the outline's own [x0, 1].
    const double phi = 2.0 * kPi * k / knots;
    const double target = x0 + (1.0 - x0) * 0.5 * (1.0 + std::cos(phi));
    const int side = 2 * k < knots ? 0 : 1;
    const std::vector<double>& xs = side_x[side];
    const std::vector<double>& ts = side_t[side];
    const size_t m =
        std::lower_bound(xs.begin(), xs.end(), target) - xs.begin();
    if (m == xs.size()) {  // beyond the side's last point: held
      out[k] = side == 0 ? out[0] : out[knots];
      continue;
    }
    if (m == 0) {
      out[k] = sy(t_nose);
      continue;
    }
    const double lo = std::min(ts[m - 1], ts[m]),
                 hi = std::max(ts[m - 1], ts[m]);
    out[k] = sy(Solve(sx, lo, hi, target));
  }
  return out;
}

}  // namespace bladepath
