// The lofted face's fast paths give exactly what the full evaluation gives:
// the in-plane section evaluation and the knot points against
// BladeSurface::Eval and KnotPoint, and the jet cache against faces that
// have never been asked anything.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "problems/blade/blade_loft.h"
#include "problems/blade/windio.h"
#include "tests/test_paths.h"

namespace bladepath {
namespace {

using Vec2 = Eigen::Vector2d;
constexpr double kTwoPi = 2.0 * M_PI;

std::shared_ptr<const BladeSurface> Surface(const std::string& file) {
  return std::make_shared<const BladeSurface>(
      ReadWindioBlade(std::string(BLADEPATH_SOURCE_DIR) +
                      "/problems/blades/windio/" + file),
      "blade");
}

const std::shared_ptr<const BladeSurface>& Iea15() {
  static const auto s = Surface("IEA-15-240-RWT.windIO2.yaml");
  return s;
}
const std::shared_ptr<const BladeSurface>& Iea34() {
  static const auto s = Surface("IEA-3.4-130-RWT.windIO1.yaml");
  return s;
}

void ExpectSame(const Vec2& a, const Vec2& b) {
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.y(), b.y());
}

TEST(BladeEval, CurveIsTheSectionsInPlanePart) {
  const BladeSurface& S = *Iea15();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Inside the data, at station ends and on the extensions past 0 and 1.
  std::vector<double> spans = {S.s_min(), -1e-3, 0.0,   0.005,
                               0.5,       1.0,   1.001, S.s_max()};
  for (int i = 0; i < 8; ++i) spans.push_back(u(rng));
  for (double s : spans) {
    const BladeSurface::Frame frame = S.SpanFrame(s);
    std::vector<double> phis = {0.0, M_PI, kTwoPi, BladeSurface::KnotPhi(7)};
    for (int i = 0; i < 20; ++i) phis.push_back(kTwoPi * u(rng));
    for (double phi : phis) {
      const BladeSurface::Section full = S.Eval(phi, frame);
      const BladeSurface::Curve curve = S.EvalCurve(phi, frame);
      ExpectSame(curve.p, full.p);
      ExpectSame(curve.p_f, full.p_f);
      ExpectSame(curve.p_ff, full.p_ff);
    }
  }
}

TEST(BladeEval, KnotPointsAreKnotPointInOnePass) {
  const BladeSurface& S = *Iea15();
  constexpr int K = BladeSurface::kKnots;
  for (double s : {S.s_min(), 0.0, 0.3, 0.7 + 1e-9, 1.0, S.s_max()}) {
    const BladeSurface::Frame frame = S.SpanFrame(s);
    for (int stride : {1, 4}) {
      std::vector<Vec2> points(K / stride + 1);
      S.KnotPoints(frame, stride, points.data());
      for (int i = 0; i <= K / stride; ++i) {
        ExpectSame(points[i], S.KnotPoint(frame, i * stride));
      }
    }
    // And the knots are the section's points there.
    for (int k = 0; k <= K; k += 8) {
      const Vec2 d = S.KnotPoint(frame, k) - S.Eval(S.KnotPhi(k), frame).p;
      EXPECT_LT(d.norm(), 1e-12 * S.max_chord()) << "s " << s << " knot " << k;
    }
  }
}

struct JetValues {
  double f;
  Vec3 g;
  Mat3 h;
};

JetValues Ask(const BladeLoftFace& face, const Vec3& p) {
  return {face.Value(p), face.Gradient(p), face.Hessian(p)};
}

// Points on, near and off both blades over the span they share: more than
// enough that some share a cache slot.
std::vector<Vec3> Points() {
  const BladeLoftFace a("a", Iea15()), b("b", Iea34());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> points;
  for (int i = 0; i < 300; ++i) {
    const Vec3 on = i % 2 == 0
                        ? a.SurfacePoint(kTwoPi * u(rng), 0.01 + 0.45 * u(rng))
                        : b.SurfacePoint(kTwoPi * u(rng), 0.01 + 0.97 * u(rng));
    const double d = i % 3 == 0 ? 0.0 : 0.4 * (u(rng) - 0.5);
    points.push_back(on + d * Vec3(u(rng), u(rng), u(rng)));
  }
  return points;
}

TEST(BladeEval, CachedJetsAreEachPointsOwn) {
  const std::vector<Vec3> points = Points();
  // Each reference from a face nothing was asked before.
  std::vector<JetValues> ref_a, ref_b;
  for (const Vec3& p : points) {
    ref_a.push_back(Ask(BladeLoftFace("a", Iea15()), p));
    ref_b.push_back(Ask(BladeLoftFace("b", Iea34()), p));
  }
  const BladeLoftFace a("a", Iea15()), b("b", Iea34());
  auto check = [&](const char* what, int i, double f, double rf) {
    EXPECT_EQ(f, rf) << what << " at point " << i;
  };
  // As solvers ask: every value, then every gradient, then every Hessian;
  // then both faces at each point in turn.
  for (size_t i = 0; i < points.size(); ++i) {
    check("a value", i, a.Value(points[i]), ref_a[i].f);
    check("b value", i, b.Value(points[i]), ref_b[i].f);
  }
  for (size_t i = 0; i < points.size(); ++i) {
    for (int r = 0; r < 3; ++r) {
      check("a gradient", i, a.Gradient(points[i])[r], ref_a[i].g[r]);
    }
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const Mat3 h = b.Hessian(points[i]);
    for (int r = 0; r < 9; ++r) check("b Hessian", i, h(r), ref_b[i].h(r));
  }
  for (size_t i = 0; i < points.size(); ++i) {
    const JetValues ja = Ask(a, points[i]), jb = Ask(b, points[i]);
    check("a value again", i, ja.f, ref_a[i].f);
    check("b value again", i, jb.f, ref_b[i].f);
    for (int r = 0; r < 9; ++r) {
      check("a Hessian again", i, ja.h(r), ref_a[i].h(r));
      check("b Hessian again", i, jb.h(r), ref_b[i].h(r));
    }
  }
  // The surfaces differ at these points, so a mix-up would have shown.
  int differ = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    differ += ref_a[i].f != ref_b[i].f;
  }
  EXPECT_EQ(differ, int(points.size()));
}

TEST(BladeEval, ANewFaceDoesNotSeeAnEarlierFacesJets) {
  const Vec3 p = BladeLoftFace("probe", Iea15()).SurfacePoint(2.0, 0.4);
  const double on_b = BladeLoftFace("b", Iea34()).Value(p);
  // Faces of one size made in turn often share an address.
  for (int i = 0; i < 4; ++i) {
    double on_a;
    {
      const auto a = std::make_unique<BladeLoftFace>("a", Iea15());
      on_a = a->Value(p);
    }
    const auto b = std::make_unique<BladeLoftFace>("b", Iea34());
    EXPECT_EQ(b->Value(p), on_b);
    EXPECT_NE(on_a, on_b);
  }
}

}  // namespace
}  // namespace bladepath
