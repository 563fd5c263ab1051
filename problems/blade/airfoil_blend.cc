#include "problems/blade/airfoil_blend.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "problems/blade/airfoil_knots.h"
#include "problems/types.h"

namespace bladepath {
namespace {

constexpr int M = kArcIntervals;

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Keeps, walking from each trailing-edge point to the leading edge (the
// first least x), the points whose x is below every point kept before them:
// both ends and the leading edge stay. Returns the largest fold dropped.
double DropFolds(AirfoilShape& a, const std::string& field) {
  const size_t n = a.x.size();
  const size_t le = std::min_element(a.x.begin(), a.x.end()) - a.x.begin();
  std::vector<bool> keep(n, true);
  double fold = 0.0, fold_x = 0.0;
  auto walk = [&](size_t from, int step) {
    double last = a.x[from];
    for (size_t i = from + step; i != le; i += step) {
      if (a.x[i] < last) {
        last = a.x[i];
      } else {
        keep[i] = false;
        if (a.x[i] - last >= fold) {
          fold = a.x[i] - last;
          fold_x = a.x[i];
        }
      }
    }
  };
  if (le > 0) walk(0, 1);
  if (le + 1 < n) walk(n - 1, -1);
  if (fold > kMaxFold) {
    throw InputError(field, "a side folds back in x by " + Num(fold) +
                                " chords at x/c = " + Num(fold_x) +
                                " (more than " + Num(kMaxFold) + ")");
  }
  size_t m = 0;
  for (size_t i = 0; i < n; ++i) {
    if (!keep[i]) continue;
    a.x[m] = a.x[i];
    a.y[m] = a.y[i];
    ++m;
  }
  a.x.resize(m);
  a.y.resize(m);
  return fold;
}

}  // namespace

BlendWeight BlendWeights(const std::vector<double>& r, double at) {
  BlendWeight w;
  if (r.size() < 2 || !(at > r.front())) return w;
  if (!(at < r.back())) {
    w.lo = r.size() - 1;
    return w;
  }
  w.lo = std::upper_bound(r.begin(), r.end(), at) - r.begin() - 1;
  const double u = (at - r[w.lo]) / (r[w.lo + 1] - r[w.lo]);
  w.w_hi = u * u * (3.0 - 2.0 * u);
  w.w_lo = 1.0 - w.w_hi;
  return w;
}

std::vector<double> CommonArcGrid(const std::vector<double>& nose_tau) {
  const int m = kArcRefine, ends = 4, nose = 16;
  std::vector<double> tau;
  for (int j = 0; j < M; ++j) {
    tau.push_back(double(j) / M);
    if (j < ends || j >= M - ends) {
      // x(tau) runs like tau^2 from a trailing edge and so does x_a(phi)
      // from phi = 0: points quadratic in tau are about even in phi there.
      const bool start = j < ends;
      for (int i = 1; i < m; ++i) {
        const double u = (start ? j + double(i) / m : M - j - double(i) / m);
        const double q = double(ends) / M * (u / ends) * (u / ends);
        tau.push_back(start ? q : 1.0 - q);
      }
      continue;
    }
    bool near_nose = false;
    for (double t : nose_tau) {
      near_nose = near_nose || std::abs(t * M - (j + 0.5)) <= nose + 0.5;
    }
    if (!near_nose) continue;
    for (int i = 1; i < m; ++i) tau.push_back((j + double(i) / m) / M);
  }
  tau.push_back(1.0);
  std::sort(tau.begin(), tau.end());
  tau.erase(std::unique(tau.begin(), tau.end()), tau.end());
  return tau;
}

std::vector<double> NormalisedArcLength(const AirfoilShape& a,
                                        const std::string& field) {
  const size_t n = a.x.size();
  if (n < 5 || a.y.size() != n) {
    throw InputError(field, "needs at least 5 points with as many x as y");
  }
  std::vector<double> t(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(a.x[i]) || !std::isfinite(a.y[i])) {
      throw InputError(field, "coordinates must be finite numbers");
    }
    if (i > 0) {
      t[i] = t[i - 1] + std::hypot(a.x[i] - a.x[i - 1], a.y[i] - a.y[i - 1]);
    }
  }
  const double total = t.back();
  if (!(total > 0.0) || !std::isfinite(total)) {
    throw InputError(field, "the outline has no length");
  }
  for (double& v : t) v /= total;
  t.back() = 1.0;
  return t;
}

ArcCurve ArcLengthCurve(const AirfoilShape& a, const std::string& field) {
  const std::vector<double> t = NormalisedArcLength(a, field);
  std::vector<double> tau, x, y;
  for (size_t i = 0; i < t.size(); ++i) {
    // A repeated point has its predecessor's tau: dropped.
    if (!tau.empty() && !(t[i] > tau.back())) continue;
    tau.push_back(t[i]);
    x.push_back(a.x[i]);
    y.push_back(a.y[i]);
  }
  // NormalisedArcLength pinned the last tau to 1: keep the last point.
  x.back() = a.x.back();
  y.back() = a.y.back();
  const OutlineCurve c = OutlineOf(tau, x, y);
  return {c.x, c.y};
}

ArcBlend::ArcBlend(const std::vector<double>& r,
                   const std::vector<const AirfoilShape*>& airfoils,
                   const std::string& field)
    : r_(r) {
  if (r.empty() || r.size() != airfoils.size()) {
    throw InputError(field, "needs one relative thickness per airfoil");
  }
  std::vector<double> noses;
  for (size_t i = 0; i < r.size(); ++i) {
    if (!std::isfinite(r[i]) || (i > 0 && !(r[i] > r[i - 1]))) {
      throw InputError(field, "relative thicknesses must increase");
    }
    const ArcCurve c = ArcLengthCurve(*airfoils[i], field);
    x_of_tau_.push_back(c.x);
    y_of_tau_.push_back(c.y);
    const std::vector<double> t = NormalisedArcLength(*airfoils[i], field);
    const std::vector<double>& x = airfoils[i]->x;
    noses.push_back(t[std::min_element(x.begin(), x.end()) - x.begin()]);
  }
  tau_ = CommonArcGrid(noses);
  x_.assign(r.size(), std::vector<double>(tau_.size()));
  y_.assign(r.size(), std::vector<double>(tau_.size()));
  for (size_t j = 0; j < tau_.size(); ++j) {
    const double t = tau_[j];
    for (size_t i = 0; i < r.size(); ++i) {
      double& xs = x_[i][j];
      double& ys = y_[i][j];
      xs = x_of_tau_[i](t);
      ys = y_of_tau_[i](t);
      // A sharp trailing edge given as one point stays one point (smoothed,
      // its two ends move apart by up to the rounding): both ends take their
      // mean, as AirfoilAtKnots does.
      const AirfoilShape& a = *airfoils[i];
      const bool ends = t == tau_.front() || t == tau_.back();
      if (ends && a.x.front() == a.x.back() && a.y.front() == a.y.back()) {
        const double t0 = tau_.front(), t1 = tau_.back();
        xs = 0.5 * (x_of_tau_[i](t0) + x_of_tau_[i](t1));
        ys = 0.5 * (y_of_tau_[i](t0) + y_of_tau_[i](t1));
      }
    }
  }
}

double ArcBlend::BlendAt(const std::vector<CubicSpline>& sides, double tau,
                         double r) const {
  return BlendWeights(r_, r).Of([&](size_t i) { return sides[i](tau); });
}

AirfoilShape ArcBlend::Blend(double r) const {
  AirfoilShape a;
  a.name = "blend";
  a.relative_thickness = r;
  a.x.resize(tau_.size());
  a.y.resize(tau_.size());
  const BlendWeight w = BlendWeights(r_, r);
  for (size_t j = 0; j < tau_.size(); ++j) {
    // A spline may overshoot the trailing edge's x = 1 by a little where
    // the outline's last points are steep: the chord ends there.
    a.x[j] = std::min(1.0, w.Of([&](size_t i) { return x_[i][j]; }));
    a.y[j] = w.Of([&](size_t i) { return y_[i][j]; });
  }
  return a;
}

AirfoilShape ArcBlend::Section(double r, const std::string& field,
                               Stats* stats) const {
  AirfoilShape a = Blend(r);
  const size_t jm = std::min_element(a.x.begin(), a.x.end()) - a.x.begin();
  double nose = a.x[jm];
  if (jm > 0 && jm + 1 < tau_.size()) {
    // Golden-section search of the blended x(tau) round the least grid
    // point: the nose between grid points, so that the leading edge the
    // loft puts at x = 0 is the blended curve's own.
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = tau_[jm - 1], hi = tau_[jm + 1];
    double t1 = hi - g * (hi - lo), t2 = lo + g * (hi - lo);
    double f1 = BlendAt(x_of_tau_, t1, r), f2 = BlendAt(x_of_tau_, t2, r);
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      if (f1 <= f2) {
        hi = t2;
        t2 = t1;
        f2 = f1;
        t1 = hi - g * (hi - lo);
        f1 = BlendAt(x_of_tau_, t1, r);
      } else {
        lo = t1;
        t1 = t2;
        f1 = f2;
        t2 = lo + g * (hi - lo);
        f2 = BlendAt(x_of_tau_, t2, r);
      }
    }
    const double t = 0.5 * (lo + hi);
    const double xt = BlendAt(x_of_tau_, t, r);
    // A nose within 1e-3 grid steps of the grid point is that point (to
    // about 1e-12 chord); closer, the two would share one phi in the loft.
    const double step =
        std::min(tau_[jm] - tau_[jm - 1], tau_[jm + 1] - tau_[jm]);
    if (xt < nose && std::abs(t - tau_[jm]) > 1e-3 * step) {
      const size_t at = t < tau_[jm] ? jm : jm + 1;
      a.x.insert(a.x.begin() + at, xt);
      a.y.insert(a.y.begin() + at, BlendAt(y_of_tau_, t, r));
      nose = xt;
    }
  }
  for (double& x : a.x) x = (x - nose) / (1.0 - nose);
  const double fold = DropFolds(a, field);
  if (stats) *stats = {nose, fold};
  return a;
}

}  // namespace bladepath
