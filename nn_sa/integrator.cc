#include "nn_sa/integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bladepath::nn_sa {

namespace {
void Size(const Path& like, Path* p) {
  if (p->rows() != like.rows()) p->resize(like.rows(), 3);
}
}  // namespace

bool Rk4Integrator::Advance(const PathRhs& f, double duration, Path* x) {
  const double h = duration / substeps_;
  for (int k = 0; k < substeps_; ++k) Step(f, h, x);
  return true;
}

bool Rk4Integrator::Step(const PathRhs& f, double h, Path* x) {
  for (Path* p : {&k1_, &k2_, &k3_, &k4_, &stage_}) Size(*x, p);
  f(*x, k1_);
  stage_ = *x + (0.5 * h) * k1_;
  f(stage_, k2_);
  stage_ = *x + (0.5 * h) * k2_;
  f(stage_, k3_);
  stage_ = *x + h * k3_;
  f(stage_, k4_);
  *x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
  evaluations_ += 4;
  return true;
}

bool Ode45Integrator::Advance(const PathRhs& f, double duration, Path* x) {
  // Butcher tableau of Dormand & Prince (1980), 5th-order solution b = a7.
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187,
                          a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33,
                          a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                          a65 = -5103.0 / 18656;
  static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                          b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // b - b* (the embedded 4th-order weights).
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695,
                          e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                          e6 = 22.0 / 525, e7 = -1.0 / 40;
  static constexpr double kPow = 1.0 / 5;
  static constexpr double kEps = std::numeric_limits<double>::epsilon();
  for (Path& k : k_) Size(*x, &k);
  Size(*x, &stage_);
  Size(*x, &next_);
  if (!(duration > 0.0)) return duration == 0.0;

  const double rtol = std::max(options_.rel_tol, 100.0 * kEps);
  const double threshold = options_.abs_tol / rtol;
  const double hmax =
      options_.max_step > 0.0 ? options_.max_step : 0.1 * duration;
  const Eigen::Index size = x->size();
  // |v_i| / max(|a_i|, |b_i|, threshold), worst component.
  const auto weighted_max = [&](const Path& v, const Path& a, const Path& b) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < size; ++i) {
      const double w =
          std::max({std::abs(a.data()[i]), std::abs(b.data()[i]), threshold});
      worst = std::max(worst, std::abs(v.data()[i]) / w);
    }
    return worst;
  };

  double t = 0.0;
  f(*x, k_[0]);
  ++evaluations_;
  // Initial step from y'(0): the step whose first-order change is about
  // 0.8 rtol^(1/5) of the weighted state.
  double absh = std::min(hmax, duration);
  const double rh = weighted_max(k_[0], *x, *x) / (0.8 * std::pow(rtol, kPow));
  if (absh * rh > 1.0) absh = 1.0 / rh;
  absh = std::max(absh, 16.0 * kEps * std::abs(t));

  for (bool done = false; !done;) {
    if (stop_ && stop_()) {
      stopped_ = true;
      return true;
    }
    const double hmin = 16.0 * kEps * std::abs(t);
    absh = std::min(hmax, std::max(hmin, absh));
    double h = absh;
    // Stretch the step onto the end point if it is within 10 % of it.
    if (1.1 * absh >= std::abs(duration - t)) {
      h = duration - t;
      absh = std::abs(h);
      done = true;
    }
    bool nofailed = true;
    double err = 0.0;
    for (;;) {
      stage_ = *x + h * a21 * k_[0];
      f(stage_, k_[1]);
      stage_ = *x + h * (a31 * k_[0] + a32 * k_[1]);
      f(stage_, k_[2]);
      stage_ = *x + h * (a41 * k_[0] + a42 * k_[1] + a43 * k_[2]);
      f(stage_, k_[3]);
      stage_ = *x + h * (a51 * k_[0] + a52 * k_[1] + a53 * k_[2] + a54 * k_[3]);
      f(stage_, k_[4]);
      stage_ = *x + h * (a61 * k_[0] + a62 * k_[1] + a63 * k_[2] + a64 * k_[3] +
                         a65 * k_[4]);
      f(stage_, k_[5]);
      const double tnew = done ? duration : t + h;
      h = tnew - t;
      next_ = *x + h * (b1 * k_[0] + b3 * k_[2] + b4 * k_[3] + b5 * k_[4] +
                        b6 * k_[5]);
      f(next_, k_[6]);
      evaluations_ += 6;
      stage_ = e1 * k_[0] + e3 * k_[2] + e4 * k_[3] + e5 * k_[4] + e6 * k_[5] +
               e7 * k_[6];
      err = absh * weighted_max(stage_, *x, next_);
      if (!std::isfinite(err)) return false;
      if (err <= rtol) break;
      ++failed_;
      if (absh <= hmin) return false;  // MATLAB: IntegrationTolNotMet
      // The first failure aims at the tolerance; later ones halve.
      absh =
          nofailed
              ? std::max(hmin,
                         absh * std::max(0.1, 0.8 * std::pow(rtol / err, kPow)))
              : std::max(hmin, 0.5 * absh);
      nofailed = false;
      h = absh;
      done = false;
    }
    ++steps_;
    t = done ? duration : t + h;
    *x = next_;
    k_[0] = k_[6];  // FSAL
    if (!done && nofailed) {
      // Grow by at most 5, aiming at 0.8 of the step that meets rtol.
      const double temp = 1.25 * std::pow(err / rtol, kPow);
      absh = temp > 0.2 ? absh / temp : 5.0 * absh;
    }
  }
  return true;
}

}  // namespace bladepath::nn_sa
