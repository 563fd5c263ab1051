#pragma once

#include <vector>

namespace bladepath {

// One-dimensional interpolants the lofted blade is built from.

// Value and first two derivatives of an interpolant at one point.
struct Sample1d {
  double v = 0.0, d1 = 0.0, d2 = 0.0;
};

// Piecewise cubic Hermite interpolation with Fritsch-Carlson slopes
// (scipy's PchipInterpolator, which WISDEM uses for windIO data): monotone
// between knots, C1. A repeated knot is a step: the curve is split there and
// each piece interpolated on its own (right-continuous at the step). Outside
// the knots the end values are held.
class Pchip {
 public:
  Pchip() = default;
  // x non-decreasing, at least one point; throws std::invalid_argument
  // otherwise (callers name the field).
  Pchip(const std::vector<double>& x, const std::vector<double>& y);
  double operator()(double t) const;
  // The derivative (one-sided from the right at a knot, from the left at the
  // last one; 0 outside the knots, where the value is held).
  double Slope(double t) const;

 private:
  std::vector<double> x_, y_, d_;  // knots, values, slopes
};

// Cubic spline through (x_i, y_i), x strictly increasing, with not-a-knot
// ends (scipy's CubicSpline default): C2, and its second derivative
// converges at O(h^2) up to the ends, where a natural spline's would be
// pinned to 0. Curvature is read from it, so the outlines of airfoils are
// interpolated by it. Outside the knots the end values are held, as Pchip
// holds them. Fewer than 4 points give the interpolating polynomial.
class CubicSpline {
 public:
  CubicSpline() = default;
  // Throws std::invalid_argument unless x strictly increases and y matches.
  CubicSpline(const std::vector<double>& x, const std::vector<double>& y);
  // A smoothing spline (Reinsch's, with his weight chosen otherwise) for
  // values rounded by up to `bound`: of the natural cubic splines minimising
  // sum r_i^2 + lambda^-1 integral y''^2, the one of largest lambda whose
  // residuals r_i all stay within `bound`. bound = 0 or fewer than 4 points
  // give the interpolating spline above.
  static CubicSpline Smoothing(const std::vector<double>& x,
                               const std::vector<double>& y, double bound);
  // The same with a bound per value (all > 0; otherwise interpolating): the
  // largest lambda with |r_i| <= bounds[i] for every i.
  static CubicSpline Smoothing(const std::vector<double>& x,
                               const std::vector<double>& y,
                               const std::vector<double>& bounds);
  double operator()(double t) const;
  // Value and derivatives within the knots (0 slope outside).
  Sample1d Eval(double t) const;

 private:
  std::vector<double> x_, y_, m_;  // knots, values, second derivatives
};

// Second derivatives at the knots of the not-a-knot cubic spline through y on
// the strictly increasing knots x (at least 4).
std::vector<double> NotAKnotSecondDerivatives(const std::vector<double>& x,
                                              const std::vector<double>& y);

// Natural cubic spline through (x_i, y_i), x strictly increasing, extended
// linearly beyond the ends (the natural end condition makes that C2).
class NaturalSpline {
 public:
  NaturalSpline() = default;
  NaturalSpline(const std::vector<double>& x, const std::vector<double>& y);
  Sample1d Eval(double t) const;
  const std::vector<double>& second_derivatives() const { return m_; }

 private:
  std::vector<double> x_, y_, m_;
  double inv_mean_h_ = 0.0;  // first guess of the interval on even grids
};

// Second derivatives at the knots of the natural cubic spline through y on
// the knots x (the tridiagonal solve alone; linear in y).
std::vector<double> NaturalSecondDerivatives(const std::vector<double>& x,
                                             const std::vector<double>& y);

// Second derivatives at the knots of the periodic cubic spline through y_k at
// k h, k = 0..n-1, period n h (cyclic tridiagonal solve; linear in y).
std::vector<double> PeriodicSecondDerivatives(const std::vector<double>& y,
                                              double h);

// Second derivatives at the knots of the clamped cubic spline through y_k at
// k h, k = 0..n-1, with first derivatives d0 at the first knot and d1 at the
// last (tridiagonal solve; linear in y, d0 and d1).
std::vector<double> ClampedSecondDerivatives(const std::vector<double>& y,
                                             double h, double d0, double d1);

// The cubic of one spline interval [x0, x0 + h] from end values y0, y1 and
// second derivatives m0, m1, at t (any t: the cubic is extended). Inline:
// the lofted surface evaluates it in its innermost loops.
inline Sample1d CubicOnInterval(double x0, double h, double y0, double y1,
                                double m0, double m1, double t) {
  const double b = (t - x0) / h, a = 1.0 - b;
  Sample1d s;
  s.v = a * y0 + b * y1 +
        ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
  s.d1 = (y1 - y0) / h +
         (-(3.0 * a * a - 1.0) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
  s.d2 = a * m0 + b * m1;
  return s;
}

// Its value alone (the same arithmetic as CubicOnInterval(..).v).
inline double CubicValueOnInterval(double x0, double h, double y0, double y1,
                                   double m0, double m1, double t) {
  const double b = (t - x0) / h, a = 1.0 - b;
  return a * y0 + b * y1 +
         ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
}

}  // namespace bladepath
