// Section shapes of the lofted blade: windIO 2.x blends airfoils point-wise
// on a common grid of normalised arc length (problems/blade/airfoil_blend.h),
// windIO 1.x chord-wise at fixed x (WISDEM). Each is checked against its
// definition computed here on its own.
#include "problems/blade/airfoil_blend.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "problems/blade/blade_interp.h"
#include "problems/blade/blade_surface.h"
#include "problems/types.h"
#include "tests/problems/blade/blade_examples.h"

namespace bladepath {
namespace {

using testing::Curve;
using testing::Naca;

constexpr int K = BladeSurface::kKnots;

double KnotX(int k) { return 0.5 * (1.0 + std::cos(BladeSurface::KnotPhi(k))); }

// A straight 10 m blade of chord 1 with no twist, pitch axis at the leading
// edge and a straight reference axis, so that a section point is (y_a, x_a).
BladeOuterShape PlainBlade(const std::vector<AirfoilShape>& airfoils,
                           const std::vector<double>& span, int major) {
  BladeOuterShape b;
  b.windio_major = major;
  b.airfoils = airfoils;
  b.airfoil_span = span;
  for (const AirfoilShape& a : airfoils) b.airfoil_names.push_back(a.name);
  b.chord = Curve({0.0, 1.0}, {1.0, 1.0});
  b.twist = Curve({0.0, 1.0}, {0.0, 0.0});
  b.pitch_axis = Curve({0.0, 1.0}, {0.0, 0.0});
  b.ref_x = Curve({0.0, 1.0}, {0.0, 0.0});
  b.ref_y = Curve({0.0, 1.0}, {0.0, 0.0});
  b.ref_z = Curve({0.0, 1.0}, {0.0, 10.0});
  return b;
}

// y_a of the loft's section at span s, at the knots 0..K.
std::vector<double> SectionY(const BladeSurface& surface, double s) {
  const BladeSurface::Frame f = surface.SpanFrame(s);
  std::vector<double> y(K + 1);
  for (int k = 0; k <= K; ++k) {
    const Eigen::Vector2d p = surface.KnotPoint(f, k);
    EXPECT_NEAR(p.y(), KnotX(k), 1e-14);  // x_a is the knot's
    y[k] = p.x();
  }
  return y;
}

// An outline by normalised polyline arc length, x and y by not-a-knot cubic
// splines in it (the points are not rounded, so no smoothing).
struct ByArc {
  explicit ByArc(const AirfoilShape& a) {
    std::vector<double> t = {0.0};
    for (size_t i = 1; i < a.x.size(); ++i) {
      t.push_back(t.back() +
                  std::hypot(a.x[i] - a.x[i - 1], a.y[i] - a.y[i - 1]));
    }
    for (double& v : t) v /= t.back();
    x = CubicSpline(t, a.x);
    y = CubicSpline(t, a.y);
  }
  CubicSpline x, y;
};

// Two airfoils blended point-wise at tau, linearly in relative thickness
// (PCHIP through two points is the line), nose at x = 0 after stretching.
struct TwoBlend {
  TwoBlend(const AirfoilShape& a, const AirfoilShape& b, double r)
      : a(a), b(b) {
    w = (r - a.relative_thickness) /
        (b.relative_thickness - a.relative_thickness);
    // The nose: the least raw x on a fine grid, then golden sections.
    double best = 0.5;
    for (int i = 0; i <= 20000; ++i) {
      const double t = 0.3 + 0.4 * i / 20000.0;
      if (RawX(t) < RawX(best)) best = t;
    }
    double lo = best - 2e-5, hi = best + 2e-5;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    while (hi - lo > 1e-14) {
      const double t1 = hi - g * (hi - lo), t2 = lo + g * (hi - lo);
      if (RawX(t1) <= RawX(t2)) {
        hi = t2;
      } else {
        lo = t1;
      }
    }
    nose_tau = 0.5 * (lo + hi);
    nose_x = RawX(nose_tau);
  }
  double RawX(double t) const { return (1 - w) * a.x(t) + w * b.x(t); }
  double X(double t) const { return (RawX(t) - nose_x) / (1.0 - nose_x); }
  double Y(double t) const { return (1 - w) * a.y(t) + w * b.y(t); }
  // y where the suction (pressure) side has x = xc: bisection in tau.
  double YAtX(double xc, bool suction) const {
    double lo = suction ? 0.0 : nose_tau, hi = suction ? nose_tau : 1.0;
    for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
      const double mid = 0.5 * (lo + hi);
      const bool aft = X(mid) > xc;  // of the wanted point
      if (aft == suction) {          // x falls along the suction side
        lo = mid;
      } else {
        hi = mid;
      }
    }
    return Y(0.5 * (lo + hi));
  }
  ByArc a, b;
  double w = 0.0, nose_tau = 0.5, nose_x = 0.0;
};

AirfoilShape Thick() { return Naca("thick", 0.04, 0.4, 0.30); }
AirfoilShape Thin() { return Naca("thin", 0.02, 0.3, 0.12); }

// The outline's own points lie on its arc-length curve at their tau.
TEST(AirfoilBlend, ArcLengthCurvePassesThroughThePoints) {
  const AirfoilShape a = Thick();
  const std::vector<double> t = NormalisedArcLength(a, "a");
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 1.0);
  const ArcCurve c = ArcLengthCurve(a, "a");
  for (size_t i = 0; i < t.size(); ++i) {
    if (i > 0) {
      EXPECT_GT(t[i], t[i - 1]);
    }
    EXPECT_NEAR(c.x(t[i]), a.x[i], 1e-15);
    EXPECT_NEAR(c.y(t[i]), a.y[i], 1e-15);
  }
}

// At an airfoil's own relative thickness the blend is that airfoil's
// resample, alone or among others.
TEST(AirfoilBlend, AtAnAirfoilsThicknessTheBlendIsThatAirfoil) {
  const AirfoilShape thin = Thin(), mid = Naca("mid", 0.03, 0.4, 0.21),
                     thick = Thick();
  const ArcBlend alone({0.30}, {&thick}, "one");
  const ArcBlend three({0.12, 0.21, 0.30}, {&thin, &mid, &thick}, "three");
  for (const auto& [blend, a] :
       {std::pair(&alone, &thick), std::pair(&three, &thin),
        std::pair(&three, &mid), std::pair(&three, &thick)}) {
    const ArcCurve c = ArcLengthCurve(*a, "a");
    const AirfoilShape b = blend->Blend(a->relative_thickness);
    ASSERT_EQ(b.x.size(), blend->tau().size());
    for (size_t j = 0; j < b.x.size(); ++j) {
      const double tau = blend->tau()[j];
      EXPECT_NEAR(b.x[j], c.x(tau), 1e-15) << a->name << " " << j;
      EXPECT_NEAR(b.y[j], c.y(tau), 1e-15) << a->name << " " << j;
    }
  }
}

// Tolerance of a loft section against the blend it is built from: the
// blended points splined again in arc length, at the knots.
constexpr double kKnotTolerance = 1e-6;

// The largest difference of a section's y at the knots from the blend's.
double WorstAtKnots(const std::vector<double>& y, const TwoBlend& blend) {
  double worst = 0.0;
  for (int k = 0; k <= K; ++k) {
    const double want = k == 0       ? blend.Y(0.0)
                        : k == K     ? blend.Y(1.0)
                        : k == K / 2 ? blend.Y(blend.nose_tau)
                                     : blend.YAtX(KnotX(k), k < K / 2);
    worst = std::max(worst, std::abs(y[k] - want));
  }
  return worst;
}

// windIO 2.x: half-way between a 30 % and a 12 % airfoil the loft's section
// is the point-wise arc-length blend, and not the chord-wise one; at the
// root, where r is the thick airfoil's, it is that airfoil's arc-length
// curve.
TEST(AirfoilBlend, Version2SectionIsThePointwiseArcLengthBlend) {
  const std::vector<AirfoilShape> airfoils = {Thick(), Thin()};
  const BladeSurface v2(PlainBlade(airfoils, {0.0, 1.0}, 2), "v2");
  const BladeSurface v1(PlainBlade(airfoils, {0.0, 1.0}, 1), "v1");
  const TwoBlend half(Thin(), Thick(), 0.21);
  EXPECT_LE(WorstAtKnots(SectionY(v2, 0.5), half), kKnotTolerance);
  // The test tells the two blends apart.
  EXPECT_GE(WorstAtKnots(SectionY(v1, 0.5), half), 100 * kKnotTolerance);
  const TwoBlend root(Thin(), Thick(), 0.30);
  EXPECT_LE(WorstAtKnots(SectionY(v2, 0.0), root), kKnotTolerance);
}

// windIO 1.x: every knot's y is the airfoils' own y at that knot (each a
// blade of one airfoil), at fixed x, blended across relative thickness with
// one pair of weights for the section (BlendWeights).
TEST(AirfoilBlend, Version1SectionIsTheChordwiseBlend) {
  const std::vector<AirfoilShape> airfoils = {
      Thick(), Naca("mid", 0.03, 0.4, 0.21), Thin()};
  const BladeOuterShape shape = PlainBlade(airfoils, {0.0, 0.4, 1.0}, 1);
  const BladeSurface surface(shape, "v1");
  std::vector<double> r;
  std::vector<std::vector<double>> alone;  // by increasing r
  for (auto it = airfoils.rbegin(); it != airfoils.rend(); ++it) {
    r.push_back(it->relative_thickness);
    const BladeSurface one(PlainBlade({*it, *it}, {0.0, 1.0}, 1), "one");
    alone.push_back(SectionY(one, 0.5));
  }
  const Pchip r_of_s({0.0, 0.4, 1.0}, {0.30, 0.21, 0.12});
  for (double s : {0.1, 0.4, 0.55, 0.8}) {
    const std::vector<double> y = SectionY(surface, s);
    const double at = r_of_s(s);
    // The smoothstep by hand: u within the bracketing pair.
    const size_t lo = at < r[1] ? 0 : 1;
    const double u = (at - r[lo]) / (r[lo + 1] - r[lo]);
    const double w = u * u * (3.0 - 2.0 * u);
    for (int k = 0; k <= K; ++k) {
      const double want = (1.0 - w) * alone[lo][k] + w * alone[lo + 1][k];
      EXPECT_NEAR(y[k], want, 1e-13) << s << " " << k;
    }
  }
}

// A symmetric 12 % or 20 % airfoil with a wave on its suction side, whose
// suction side is so much longer than its pressure side that its nose
// lies far from tau = 1/2, and its mirror image, which a file may label
// with another relative thickness.
AirfoilShape Wavy(double amplitude, double t) {
  AirfoilShape a = Naca("wavy", 0.0, 0.4, t);
  for (size_t i = 0; i < a.x.size() / 2; ++i) {
    const double x = a.x[i];
    a.y[i] += 4.0 * amplitude * x * (1.0 - x) * std::sin(12.0 * M_PI * x);
  }
  return a;
}
AirfoilShape Mirrored(AirfoilShape a, double r) {
  a.name = "mirrored";
  a.relative_thickness = r;
  std::reverse(a.x.begin(), a.x.end());
  std::reverse(a.y.begin(), a.y.end());
  for (double& y : a.y) y = -y;
  return a;
}

// Blended point-wise, each with its mirror image, the sides fold back in x
// or cross on the way: an InputError naming the field and the span. The
// chord-wise blend of the same airfoils is sound.
TEST(AirfoilBlend, BlendsThatFoldOrCrossNameTheField) {
  const std::vector<std::pair<AirfoilShape, std::string>> cases = {
      {Wavy(0.06, 0.12), "a side folds back in x by "},
      {Wavy(0.04, 0.20), "the suction and pressure sides cross at x/c = "}};
  for (const auto& [wavy, what] : cases) {
    const std::vector<AirfoilShape> airfoils = {
        wavy, Mirrored(wavy, wavy.relative_thickness + 0.02)};
    EXPECT_NO_THROW(BladeSurface(PlainBlade(airfoils, {0.0, 1.0}, 1), "v1"));
    try {
      const BladeSurface v2(PlainBlade(airfoils, {0.0, 1.0}, 2), "blade");
      ADD_FAILURE() << "no error for: " << what;
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind("blade: airfoils blended at span ", 0), 0u)
          << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
    }
  }
}

}  // namespace
}  // namespace bladepath
