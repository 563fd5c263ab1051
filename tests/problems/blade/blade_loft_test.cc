// The lofted blade surface: derivatives against central differences, nearest
// points against brute force, surface coordinates (a blade of circles
// against the cylinder's closed forms: blade_circle_test.cc).
#include "problems/blade/blade_loft.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "problems/blade/blade_interp.h"
#include "problems/blade/blade_solid.h"
#include "problems/problem.h"
#include "tests/problems/blade/blade_examples.h"

namespace bladepath {
namespace {

using testing::kTwoPi;
using testing::Loft;
using testing::NacaBlade;
using Vec2 = Eigen::Vector2d;

// Inward unit normal of the section curve at (phi, s), in the plane.
Vec2 InwardNormal(const BladeSurface& surface, double phi, double s) {
  const Vec2 t = surface.Eval(phi, s).p_f.normalized();
  return surface.orientation() * Vec2(t.y(), -t.x());
}

// A section plane's in-plane vector v in the blade frame.
Vec3 InBlade(const BladeSurface& surface, double s, const Vec2& v) {
  const BladeSurface::Frame f = surface.SpanFrame(s);
  return surface.Place(f, v) - surface.Place(f, Vec2::Zero());
}

Vec3 Offset(const BladeLoftFace& face, double phi, double s, double d) {
  const Vec2 n = InwardNormal(face.surface(), phi, s);
  return face.SurfacePoint(phi, s) + d * InBlade(face.surface(), s, n);
}

// The example blades: sections in planes z = const and normal to a curved
// axis.
std::vector<BladeOuterShape> Blades() {
  return {NacaBlade(), testing::TiltedNacaBlade()};
}

// Points round a NACA blade: on, just off and further off the sides
// (leading edge included), and about the blunt trailing edge.
std::vector<Vec3> TestPoints(const BladeLoftFace& face) {
  std::vector<Vec3> points;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 40; ++i) {
    const double phi = 0.3 + (kTwoPi - 0.6) * u(rng);
    const double s = 0.05 + 0.9 * u(rng);
    for (double d : {0.0, 4e-3, -4e-3, -0.2, 0.3}) {
      points.push_back(Offset(face, phi, s, d));
    }
  }
  for (double s : {0.2, 0.7}) {  // leading edge
    for (double d : {0.0, 2e-3, -2e-3, -0.05}) {
      points.push_back(Offset(face, M_PI, s, d));
      points.push_back(Offset(face, M_PI + 0.02, s, d));
    }
  }
  const BladeSurface& surface = face.surface();
  for (double s : {0.3, 0.8}) {  // trailing edge
    const BladeSurface::Section a = surface.Eval(0.0, s);
    const BladeSurface::Section b = surface.Eval(kTwoPi, s);
    const Vec2 mid = 0.5 * (a.p + b.p);
    const Vec2 d = (a.p - b.p).normalized();
    const Vec2 back = surface.orientation() * Vec2(-d.y(), d.x());
    const BladeSurface::Frame f = surface.SpanFrame(s);
    for (double e : {1e-4, 0.01, 0.2}) {
      points.push_back(surface.Place(f, mid + e * back));  // behind the segment
    }
    // Just inside the segment, and beyond the suction corner.
    points.push_back(surface.Place(f, mid - 2e-4 * back));
    points.push_back(surface.Place(f, a.p + 0.01 * (back + d)));
  }
  return points;
}

TEST(BladeInterp, PeriodicSplineOfASineIsFourthOrder) {
  const int n = 64;
  const double h = kTwoPi / n;
  std::vector<double> y(n);
  for (int k = 0; k < n; ++k) y[k] = std::sin(k * h);
  const std::vector<double> m = PeriodicSecondDerivatives(y, h);
  double err = 0.0;
  for (int k = 0; k < n; ++k) {
    const Sample1d c = CubicOnInterval(k * h, h, y[k], y[(k + 1) % n], m[k],
                                       m[(k + 1) % n], (k + 0.5) * h);
    err = std::max(err, std::abs(c.v - std::sin((k + 0.5) * h)));
  }
  EXPECT_LT(err, 5.0 / 384.0 * std::pow(h, 4));
}

TEST(BladeInterp, PchipIsExactOnLinesAndHoldsSteps) {
  const Pchip line({0.0, 1.0, 3.0, 4.0}, {1.0, 3.0, 7.0, 9.0});
  for (double t : {0.0, 0.3, 1.7, 3.9})
    EXPECT_NEAR(line(t), 1.0 + 2.0 * t, 1e-14);
  const Pchip step({0.0, 1.0, 1.0, 2.0}, {0.0, 0.0, 1.0, 1.0});
  EXPECT_EQ(step(0.5), 0.0);
  EXPECT_EQ(step(1.0), 1.0);
  EXPECT_EQ(step(1.5), 1.0);
}

// F's gradient and Hessian against central differences of F and grad F.
TEST(BladeLoft, GradientAndHessianMatchCentralDifferences) {
  for (const BladeOuterShape& blade : Blades()) {
    const auto face = Loft(blade);
    const double h = 1e-6;
    int checked = 0;
    for (const Vec3& p : TestPoints(*face)) {
      const Vec3 g = face->Gradient(p);
      const Mat3 hess = face->Hessian(p);
      Vec3 fd_g;
      Mat3 fd_h;
      for (int i = 0; i < 3; ++i) {
        const Vec3 e = h * Vec3::Unit(i);
        fd_g[i] = (face->Value(p + e) - face->Value(p - e)) / (2 * h);
        fd_h.col(i) = (face->Gradient(p + e) - face->Gradient(p - e)) / (2 * h);
      }
      EXPECT_LE((fd_g - g).norm(), 1e-7 * (1.0 + g.norm())) << p.transpose();
      EXPECT_LE((fd_h - hess).norm(), 1e-5 * (1.0 + hess.norm()))
          << p.transpose() << "\n"
          << hess << "\nfd\n"
          << fd_h;
      EXPECT_LE((hess - hess.transpose()).norm(), 1e-12 * (1.0 + hess.norm()));
      ++checked;
    }
    EXPECT_GT(checked, 200);
  }
}

// F = 0 on the surface, F > 0 inside, and F is the in-plane signed distance.
TEST(BladeLoft, ValueIsTheInPlaneSignedDistance) {
  for (const BladeOuterShape& blade : Blades()) {
    const auto face = Loft(blade);
    for (double s : {0.1, 0.5, 0.9}) {
      for (double phi : {0.9, 1.5, M_PI, 4.0, 5.4}) {
        EXPECT_NEAR(face->Value(face->SurfacePoint(phi, s)), 0.0, 1e-12);
        EXPECT_NEAR(face->Value(Offset(*face, phi, s, 0.003)), 0.003, 1e-12);
        EXPECT_NEAR(face->Value(Offset(*face, phi, s, -0.3)), -0.3, 1e-12);
      }
    }
  }
}

// Brute force: the surface sampled densely (side and trailing-edge strip),
// the best sample refined by Newton on (a, s) with the surface's own
// derivatives.
struct BruteForce {
  const BladeSurface& surface;
  // The in-plane patch point q(a, s) and its derivatives, placed at
  // x = r + M (q, 0) (M = I, r = (0, 0, z) untilted).
  struct Lifted {
    Vec3 x, x_a, x_s, x_aa, x_as, x_ss;
  };
  static Vec3 L(const Vec2& v) { return Vec3(v.x(), v.y(), 0.0); }
  Lifted Lift(bool strip, double a, double s) const {
    const BladeSurface::Frame f = surface.SpanFrame(s);
    const BladeSurface::Section c =
        strip ? surface.EvalSegment(a, f) : surface.Eval(a, f);
    const BladeSurface::Plane& m = f.plane;
    Lifted out;
    out.x = m.r + m.m * L(c.p);
    out.x_a = m.m * L(c.p_f);
    out.x_s = m.r_s + m.m_s * L(c.p) + m.m * L(c.p_s);
    out.x_aa = m.m * L(c.p_ff);
    out.x_as = m.m_s * L(c.p_f) + m.m * L(c.p_fs);
    out.x_ss =
        m.r_ss + m.m_ss * L(c.p) + 2.0 * m.m_s * L(c.p_s) + m.m * L(c.p_ss);
    return out;
  }
  Vec3 Point(bool strip, double a, double s, Vec3* x_a, Vec3* x_s) const {
    const Lifted l = Lift(strip, a, s);
    *x_a = l.x_a;
    *x_s = l.x_s;
    return l.x;
  }
  struct Sample {
    double d2;
    bool strip;
    double a, s;
  };
  // Second derivatives of a patch point.
  void Second(bool strip, double a, double s, Vec3* x_aa, Vec3* x_as,
              Vec3* x_ss) const {
    const Lifted l = Lift(strip, a, s);
    *x_aa = l.x_aa;
    *x_as = l.x_as;
    *x_ss = l.x_ss;
  }
  // Newton on |x(a, s) - p|^2 from one sample (Gauss-Newton where the
  // Hessian is not positive definite), backtracking, with a held at its
  // bound when the step pushes past it.
  double Refine(const Vec3& p, const Sample& start) const {
    double a = start.a, s = start.s;
    const double a_max = start.strip ? 1.0 : kTwoPi;
    Vec3 xa, xs, xaa, xas, xss;
    double e = start.d2;
    for (int it = 0; it < 200; ++it) {
      const Vec3 r = Point(start.strip, a, s, &xa, &xs) - p;
      Second(start.strip, a, s, &xaa, &xas, &xss);
      const Vec2 g(xa.dot(r), xs.dot(r));
      Eigen::Matrix2d jtj, h;
      jtj << xa.dot(xa), xa.dot(xs), xa.dot(xs), xs.dot(xs);
      h = jtj;
      h(0, 0) += r.dot(xaa);
      h(0, 1) += r.dot(xas);
      h(1, 0) += r.dot(xas);
      h(1, 1) += r.dot(xss);
      const bool held = (a <= 0.0 && g[0] > 0.0) || (a >= a_max && g[0] < 0.0);
      Vec2 step;
      if (held) {
        step = Vec2(0.0, -g[1] / (h(1, 1) > 0.0 ? h(1, 1) : jtj(1, 1)));
      } else if (h.determinant() > 0.0 && h(0, 0) > 0.0) {
        step = -h.ldlt().solve(g);
      } else {
        step = -jtj.ldlt().solve(g);
      }
      double t = 1.0, na = a, ns = s, ne = e;
      for (int ls = 0; ls < 60; ++ls, t *= 0.5) {
        na = std::clamp(a + t * step[0], 0.0, a_max);
        ns = std::clamp(s + t * step[1], surface.s_min(), surface.s_max());
        ne = (Point(start.strip, na, ns, &xa, &xs) - p).squaredNorm();
        if (ne <= e) break;
      }
      if (!(ne <= e)) break;
      const bool done = std::abs(na - a) + std::abs(ns - s) < 1e-15;
      a = na, s = ns, e = ne;
      if (done) break;
    }
    return std::sqrt(e);
  }
  double Distance(const Vec3& p) const {
    // The best sample of each patch and of each span row, refined.
    std::vector<Sample> best;
    Sample side{1e300, false, 0, 0}, strip{1e300, true, 0, 0};
    for (int j = 0; j <= 200; ++j) {
      const double s =
          surface.s_min() + (surface.s_max() - surface.s_min()) * j / 200;
      // The samples: the section's points alone, placed in its plane.
      const BladeSurface::Frame f = surface.SpanFrame(s);
      Sample row{1e300, false, 0, 0};
      for (int i = 0; i <= 1024; ++i) {
        const double a = kTwoPi * i / 1024;
        const Vec3 x = surface.Place(f, surface.EvalCurve(a, f).p);
        const double d = (x - p).squaredNorm();
        if (d < row.d2) row = {d, false, a, s};
      }
      const Vec2 ca = surface.EvalCurve(0.0, f).p;
      const Vec2 cb = surface.EvalCurve(kTwoPi, f).p;
      for (int i = 0; i <= 16; ++i) {
        const Vec3 x = surface.Place(f, cb + i / 16.0 * (ca - cb));
        const double d = (x - p).squaredNorm();
        if (d < strip.d2) strip = {d, true, i / 16.0, s};
      }
      best.push_back(row);
      if (row.d2 < side.d2) side = row;
    }
    std::sort(best.begin(), best.end(),
              [](const Sample& x, const Sample& y) { return x.d2 < y.d2; });
    best.resize(6);
    best.push_back(side);
    best.push_back(strip);
    double d = 1e300;
    for (const Sample& b : best) d = std::min(d, Refine(p, b));
    return d;
  }
};

TEST(BladeLoft, NearestPointsMatchBruteForce) {
  for (const BladeOuterShape& blade : Blades()) {
    const auto face = Loft(blade);
    const BruteForce brute{face->surface()};
    std::vector<Vec3> points = TestPoints(*face);
    // And far points round the blade.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 8; ++i) {
      points.emplace_back(4.0 * u(rng), 4.0 * u(rng), 10.0 + 9.0 * u(rng));
    }
    int n = 0;
    for (size_t i = 0; i < points.size(); i += 11) {  // a spread subset
      const Vec3& p = points[i];
      Vec3 q;
      ASSERT_TRUE(face->NearestSurfacePoint(p, &q));
      EXPECT_LE(std::abs(face->Value(q)), 1e-10) << p.transpose();
      const double expected = brute.Distance(p);
      EXPECT_LE((q - p).norm(), expected + 1e-9) << p.transpose();
      EXPECT_GE((q - p).norm(), expected - 1e-9) << p.transpose();
      ++n;
    }
    EXPECT_GT(n, 20);
  }
}

TEST(BladeSolid, SurfaceCoordinatesResolveOnTheSurface) {
  const auto solid = MakeBladeSolid(NacaBlade(), 0.1, 0.9, "solid");
  const auto& face = dynamic_cast<const BladeLoftFace&>(solid->face(0));
  const BladeSurface& surface = face.surface();
  for (const std::string side : {"suction", "pressure"}) {
    for (double s : {0.1, 0.35, 0.9}) {
      for (double x_c : {0.0, 0.25, 0.6, 1.0}) {
        const nlohmann::json c = {{"s", s}, {"side", side}, {"x_c", x_c}};
        const Vec3 p = BladeSurfacePoint(*solid, c, "start");
        EXPECT_NEAR(face.Value(p), 0.0, 1e-12);
        EXPECT_LE(solid->BoundaryDistance(p), 1e-9);
        // Back to the section frame: chord coordinate and side.
        const BladeSurface::Frame f = surface.SpanFrame(s);
        EXPECT_NEAR(p.z(), f.ref_z.v, 1e-12);
        const Vec2 r = (p.head<2>() - Vec2(f.ref_x.v, f.ref_y.v)) / f.chord.v;
        const double y_a = f.cos_t * r.x() - f.sin_t * r.y();
        const double x_a = f.sin_t * r.x() + f.cos_t * r.y() + f.pitch_axis.v;
        EXPECT_NEAR(x_a, x_c, 1e-12);
        if (x_c > 0.0 && x_c < 1.0) {
          EXPECT_EQ(y_a > 0.0, side == "suction") << s << " " << x_c;
        }
      }
    }
  }
}

TEST(BladeSolid, BadSurfaceCoordinatesNameTheField) {
  const auto blade = MakeBladeSolid(NacaBlade(), 0.1, 0.9, "solid");
  auto message = [&](const Solid& solid, const nlohmann::json& c) {
    try {
      BladeSurfacePoint(solid, c, "start");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(*blade, {{"s", 0.3}, {"side", "top"}, {"x_c", 0.4}}),
            "start.side: must be \"suction\" or \"pressure\"");
  EXPECT_EQ(message(*blade, {{"s", 0.3}, {"side", "suction"}, {"x_c", 1.4}}),
            "start.x_c: must be in [0, 1]");
  EXPECT_EQ(message(*blade, {{"s", 0.95}, {"side", "suction"}, {"x_c", 0.4}}),
            "start.s: must lie within the solid's span");
  EXPECT_NE(message(*blade, {{"s", 0.3}, {"x_c", 0.4}}).find("start"),
            std::string::npos);
  // On a solid that is not a blade, through the problem parser.
  const nlohmann::json j = {
      {"name", "cyl"},
      {"solid",
       {{"type", "cylinder"}, {"radius", 1.0}, {"z_min", 0.0}, {"z_max", 2.0}}},
      {"start", {{"s", 0.3}, {"side", "suction"}, {"x_c", 0.4}}},
      {"goal", {1.0, 0.0, 1.0}},
      {"waypoints", 10},
      {"feasibility", "outside"}};
  try {
    ParseProblem(j);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "start");
  }
  try {
    MakeBladeSolid(NacaBlade(), 0.5, 0.2, "solid");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "solid.span");
  }
}

}  // namespace
}  // namespace bladepath
