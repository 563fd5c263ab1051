// nn_sa's ode45 (nn_sa/integrator.h) against closed-form solutions at
// MATLAB's default tolerances, and step for step against a scalar
// transcription of the algorithm of Shampine & Reichelt (1997), "The MATLAB
// ODE Suite", as MATLAB's ode45 implements it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "nn_sa/integrator.h"

namespace bladepath {
namespace {

struct Trace {
  double y = 0.0;
  long steps = 0, failed = 0, evaluations = 0;
  double first_step = 0.0;
};

// The textbook loop for a scalar y' = f(y) over [0, tf], written
// independently of the library's: Dormand-Prince weights, error
// |h sum e_j k_j| / max(|y|, |ynew|, AbsTol/RelTol) <= RelTol, initial step
// min(MaxStep, tf, 1 / rh), every step at most MaxStep = tf / 10, growth 1 /
// (1.25 (err/rtol)^.2) at most 5 after a clean step, first failure max(0.1, 0.8
// (rtol/err)^.2), later ones 1/2, the last step stretched onto tf within 10 %.
Trace Textbook(const std::function<double(double)>& f, double y, double tf,
               double rtol = 1e-3, double atol = 1e-6) {
  const double c[7][6] = {
      {0, 0, 0, 0, 0, 0},
      {1.0 / 5, 0, 0, 0, 0, 0},
      {3.0 / 40, 9.0 / 40, 0, 0, 0, 0},
      {44.0 / 45, -56.0 / 15, 32.0 / 9, 0, 0, 0},
      {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729, 0, 0},
      {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656,
       0},
      {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  const double e[7] = {
      71.0 / 57600,      0,          -71.0 / 16695, 71.0 / 1920,
      -17253.0 / 339200, 22.0 / 525, -1.0 / 40};
  Trace out;
  const double thr = atol / rtol, hmax = 0.1 * tf;
  double t = 0.0, k[7];
  k[0] = f(y);
  out.evaluations = 1;
  double absh = std::min(hmax, tf);
  const double rh =
      std::abs(k[0]) / std::max(std::abs(y), thr) / (0.8 * std::pow(rtol, 0.2));
  if (absh * rh > 1) absh = 1 / rh;
  out.first_step = absh;
  bool done = false;
  while (!done) {
    absh = std::min(hmax, absh);
    double h = absh;
    if (1.1 * absh >= tf - t) {
      h = tf - t;
      absh = h;
      done = true;
    }
    bool nofailed = true;
    double err, ynew;
    for (;;) {
      for (int s = 1; s < 7; ++s) {
        double sum = 0;
        for (int j = 0; j < s; ++j) sum += c[s][j] * k[j];
        const double ys = y + h * sum;
        if (s == 6) ynew = ys;
        k[s] = f(ys);
      }
      out.evaluations += 6;
      double fe = 0;
      for (int j = 0; j < 7; ++j) fe += e[j] * k[j];
      err = absh * std::abs(fe) / std::max({std::abs(y), std::abs(ynew), thr});
      if (err <= rtol) break;
      ++out.failed;
      absh = nofailed ? absh * std::max(0.1, 0.8 * std::pow(rtol / err, 0.2))
                      : 0.5 * absh;
      nofailed = false;
      h = absh;
      done = false;
    }
    ++out.steps;
    t += h;
    y = ynew;
    k[0] = k[6];
    if (!done && nofailed) {
      const double temp = 1.25 * std::pow(err / rtol, 0.2);
      absh = temp > 0.2 ? absh / temp : 5 * absh;
    }
  }
  out.y = y;
  return out;
}

// One moving coordinate y' = g(y) in a path whose other coordinates are
// still: with the worst-component norm the steps are the scalar problem's.
Trace Library(const std::function<double(double)>& g, double y0, double tf,
              int rows) {
  nn_sa::Ode45Integrator ode45;
  const nn_sa::PathRhs f = [&](const Eigen::Ref<const Path>& x,
                               Eigen::Ref<Path> v) {
    v.setZero();
    v(0, 0) = g(x(0, 0));
  };
  Path x = Path::Constant(rows, 3, 0.5);
  x(0, 0) = y0;
  EXPECT_TRUE(ode45.Advance(f, tf, &x));
  Trace out;
  out.y = x(0, 0);
  out.steps = ode45.steps();
  out.failed = ode45.failed_steps();
  out.evaluations = ode45.evaluations();
  return out;
}

TEST(NnSaOde45, DecayMeetsItsClosedFormAtMatlabDefaults) {
  // y' = -y, y(0) = 1 over [0, 10]: MaxStep 1, first step
  // 1 / (1 / (0.8 * 1e-3^0.2)) = 0.200951.
  const auto g = [](double y) { return -y; };
  const Trace t = Textbook(g, 1.0, 10.0);
  EXPECT_NEAR(t.first_step, 0.8 * std::pow(1e-3, 0.2), 1e-15);
  const Trace l = Library(g, 1.0, 10.0, 1);
  EXPECT_NEAR(l.y, std::exp(-10.0), 1e-3 * std::exp(-10.0) + 1e-6);
  EXPECT_EQ(l.steps, t.steps);
  EXPECT_EQ(l.failed, t.failed);
  EXPECT_EQ(l.evaluations, t.evaluations);
  EXPECT_EQ(l.evaluations, 1 + 6 * (l.steps + l.failed));
  EXPECT_NEAR(l.y, t.y, 1e-15);
}

TEST(NnSaOde45, LogisticGrowthWithFailedStepsMatchesTheTextbook) {
  // y' = 8 y (1 - y), y(0) = 1e-3: y = 1 / (1 + 999 e^(-8t)). The steep
  // front forces rejected steps; the counts must still agree.
  const auto g = [](double y) { return 8.0 * y * (1.0 - y); };
  const double tf = 3.0;
  const Trace t = Textbook(g, 1e-3, tf);
  const Trace l = Library(g, 1e-3, tf, 5);
  const double exact = 1.0 / (1.0 + 999.0 * std::exp(-8.0 * tf));
  EXPECT_NEAR(l.y, exact, 2e-3 * exact);
  EXPECT_EQ(l.steps, t.steps);
  EXPECT_EQ(l.failed, t.failed);
  EXPECT_EQ(l.evaluations, t.evaluations);
  EXPECT_NEAR(l.y, t.y, 1e-14);
  EXPECT_GE(l.steps, 10);  // MaxStep = tf / 10
}

TEST(NnSaOde45, StillCoordinatesDoNotLoosenTheErrorNorm) {
  // An RMS norm over 3N coordinates would let the one moving coordinate's
  // error grow by sqrt(3N); the worst component does not.
  const auto g = [](double y) { return -40.0 * (y - std::cos(y)); };
  const Trace one = Library(g, 2.0, 1.0, 1);
  const Trace many = Library(g, 2.0, 1.0, 100);
  EXPECT_EQ(one.steps, many.steps);
  EXPECT_EQ(one.failed, many.failed);
  EXPECT_EQ(one.y, many.y);
}

TEST(NnSaOde45, OscillatorOverOnePeriod) {
  // x'' = -x as two coordinates of one row: (cos t, -sin t) at t = 2 pi.
  nn_sa::Ode45Integrator ode45;
  const nn_sa::PathRhs f = [](const Eigen::Ref<const Path>& x,
                              Eigen::Ref<Path> v) {
    v.setZero();
    v(0, 0) = x(0, 1);
    v(0, 1) = -x(0, 0);
  };
  Path x = Path::Zero(1, 3);
  x(0, 0) = 1.0;
  ASSERT_TRUE(ode45.Advance(f, 2.0 * M_PI, &x));
  // Each step meets 1e-3 relative; over ~10 to 20 steps the global error
  // stays within a few 1e-3.
  EXPECT_NEAR(x(0, 0), 1.0, 5e-3);
  EXPECT_NEAR(x(0, 1), 0.0, 5e-3);
  EXPECT_GE(ode45.steps(), 10);
}

TEST(NnSaOde45, StopHookEndsTheCallBetweenSteps) {
  // y' = -y over [0, 10]: stopped before its fourth step, the call has
  // taken three steps, and the state is between y(0) and y(10).
  const nn_sa::PathRhs f = [](const Eigen::Ref<const Path>& x,
                              Eigen::Ref<Path> v) { v = -x; };
  nn_sa::Ode45Integrator ode45;
  int asked = 0;
  ode45.set_stop([&] { return ++asked > 3; });
  Path x = Path::Ones(2, 3);
  ASSERT_TRUE(ode45.Advance(f, 10.0, &x));
  EXPECT_TRUE(ode45.stopped());
  EXPECT_EQ(ode45.steps(), 3);
  EXPECT_LT(x(0, 0), 1.0);
  EXPECT_GT(x(0, 0), std::exp(-10.0));
}

}  // namespace
}  // namespace bladepath
