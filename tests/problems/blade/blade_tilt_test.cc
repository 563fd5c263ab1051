// windIO 2.x sections normal to the curved reference axis: the section
// planes against the axis tangent from the PCHIP data (computed here), the
// plane's rotation and its span derivatives, a blade of circles on a tilted
// straight axis against the tilted cylinder's closed form, and windIO 1.x
// sections still in planes z = const.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "problems/blade/blade_interp.h"
#include "problems/blade/blade_loft.h"
#include "problems/blade/blade_solid.h"
#include "problems/blade/windio.h"
#include "tests/problems/blade/blade_examples.h"
#include "tests/test_paths.h"

namespace bladepath {
namespace {

using testing::CircleBlade;
using testing::kTwoPi;
using testing::Loft;
using testing::TiltedNacaBlade;
using Vec2 = Eigen::Vector2d;

// The reference axis' unit tangent at s from one-sided second-order
// differences of PCHIP on the shape's own grids, within one PCHIP interval
// (towards the span's inside; no knot lies within 2 h of the s tested).
Vec3 Tangent(const BladeOuterShape& b, double s) {
  const double h = s < 0.5 ? 1e-5 : -1e-5;
  Vec3 t;
  const SpanCurve* c[3] = {&b.ref_x, &b.ref_y, &b.ref_z};
  for (int i = 0; i < 3; ++i) {
    const Pchip p(c[i]->grid, c[i]->values);
    t[i] = (-3.0 * p(s) + 4.0 * p(s + h) - p(s + 2.0 * h)) / (2.0 * h);
  }
  return t.normalized();
}

Vec3 AxisPoint(const BladeOuterShape& b, double s) {
  return Vec3(Pchip(b.ref_x.grid, b.ref_x.values)(s),
              Pchip(b.ref_y.grid, b.ref_y.values)(s),
              Pchip(b.ref_z.grid, b.ref_z.values)(s));
}

// Every surface point S(phi, s) lies in the plane through the axis point
// r(s) normal to the tangent: to round-off and the test tangent's error at
// the stations, where the splined angles and axis take PCHIP's values, and
// to the splines' accuracy between them. F vanishes on it.
TEST(BladeTilt, SectionsLieNormalToTheAxisTangent) {
  const BladeOuterShape blade = TiltedNacaBlade();
  const auto face = Loft(blade);
  const BladeSurface& S = face->surface();
  ASSERT_TRUE(S.tilted());
  double max_tilt = 0.0, at_station = 0.0, off_station = 0.0;
  for (int i = 0; i <= 80; ++i) {
    const bool station = i % 2 == 0;
    // Stations j / 200 with j = 5 i / 2; between stations at odd i.
    const double s = (2.5 * i + (station ? 0.0 : 0.37)) / 200.0;
    if (s > 1.0) continue;
    const Vec3 t = Tangent(blade, s);
    const BladeSurface::Frame f = S.SpanFrame(s);
    if (station) {
      EXPECT_LE((S.Axis(f) - AxisPoint(blade, s)).norm(), 1e-12 * 20.0);
      EXPECT_NEAR(f.plane.m(0, 1), 0.0, 1e-15);  // the twist correction
    }
    max_tilt = std::max(max_tilt, std::acos(std::min(1.0, t.z())));
    for (double phi : {0.0, 0.7, 1.9, M_PI, 4.1, 5.6, kTwoPi}) {
      const Vec3 x = face->SurfacePoint(phi, s);
      const double off = std::abs(t.dot(x - S.Axis(f)));
      (station ? at_station : off_station) =
          std::max(station ? at_station : off_station, off);
      EXPECT_NEAR(face->Value(x), 0.0, 1e-12) << s << " " << phi;
    }
  }
  std::printf(
      "max tilt %.4f rad; off-plane at stations %.3g m, between %.3g m\n",
      max_tilt, at_station, off_station);
  EXPECT_GT(max_tilt, 0.1);  // the axis is tilted, by up to 16 degrees
  EXPECT_LE(at_station, 1e-9);
  EXPECT_LE(off_station, 2e-5);  // chord <= 3 m
}

// M is a rotation; its span derivatives and the axis' are those of
// PlaneAt's own values, with a roll (axis curved in x and y) and without
// (prebend alone).
TEST(BladeTilt, PlaneRotationAndDerivatives) {
  BladeOuterShape prebent = TiltedNacaBlade();
  prebent.ref_y = testing::Curve({0.0, 1.0}, {0.0, 0.0});
  for (const BladeOuterShape& blade : {TiltedNacaBlade(), prebent}) {
    const auto face = Loft(blade);
    const BladeSurface& S = face->surface();
    const double h = 1e-6;
    for (double s : {0.0131, 0.2537, 0.5029, 0.7719, 0.9871}) {
      const BladeSurface::Plane p = S.PlaneAt(s);
      EXPECT_LE((p.m.transpose() * p.m - Mat3::Identity()).norm(), 1e-14);
      EXPECT_NEAR(p.m.determinant(), 1.0, 1e-14);
      const BladeSurface::Plane a = S.PlaneAt(s - h), b = S.PlaneAt(s + h);
      EXPECT_LE((p.m_s - (b.m - a.m) / (2 * h)).norm(), 1e-8);
      EXPECT_LE((p.m_ss - (b.m_s - a.m_s) / (2 * h)).norm(), 1e-6);
      EXPECT_LE((p.r_s - (b.r - a.r) / (2 * h)).norm(), 1e-7);
      EXPECT_LE((p.r_ss - (b.r_s - a.r_s) / (2 * h)).norm(), 1e-5);
    }
  }
}

// A point p off the surface: F is the signed distance within the section
// plane through p, whose span SectionSpan finds (p - r(s) normal to n(s)).
TEST(BladeTilt, SectionSpanPutsThePointInItsPlane) {
  const auto face = Loft(TiltedNacaBlade());
  const BladeSurface& S = face->surface();
  for (double s : {0.05, 0.4, 0.93}) {
    const BladeSurface::Frame f = S.SpanFrame(s);
    for (const Vec2& q : {Vec2(0.3, -0.5), Vec2(-1.0, 2.0), Vec2(0.0, 0.0)}) {
      const Vec3 p = S.Place(f, q);
      EXPECT_NEAR(S.SectionSpan(p), s, 1e-13);
      EXPECT_LE((S.InPlane(f, p) - q).norm(), 1e-13);
    }
  }
}

// A blade of circles on a straight tilted axis is a tilted cylinder: F is
// R minus the distance from the axis line (to the section spline's
// accuracy, as on the straight blade: blade_circle_test.cc), and F, its
// gradient and the nearest surface points are those of the same blade
// along z, turned by the constant M (to round-off).
TEST(BladeTilt, CirclesOnATiltedAxisAreATiltedCylinder) {
  const double radius = 0.95, length = 4.0;
  const Vec3 axis(0.6, -0.4, length);
  BladeOuterShape b = CircleBlade(radius, length);
  b.windio_major = 2;
  b.ref_x = testing::Curve({0.0, 1.0}, {0.0, axis.x()});
  b.ref_y = testing::Curve({0.0, 1.0}, {0.0, axis.y()});
  const auto face = Loft(b);
  const auto along_z = Loft(CircleBlade(radius, axis.norm()));
  const Vec3 t = axis.normalized();
  const Mat3 m = face->surface().PlaneAt(0.5).m;
  EXPECT_LE((m.col(2) - t).norm(), 1e-15);
  for (int j = 0; j <= 10; ++j) {
    for (int i = 0; i < 50; ++i) {
      const Vec3 x = face->SurfacePoint(kTwoPi * (i + 0.37) / 50, j / 10.0);
      EXPECT_NEAR((x - x.dot(t) * t).norm(), radius, 1e-9 * radius);
    }
  }
  const Vec3 u = t.cross(Vec3::UnitX()).normalized(), v = t.cross(u);
  int n = 0;
  for (double angle : {0.2, 1.0, 2.5, 4.0, 6.0}) {
    for (double rho : {radius, 0.9, 1.3, 0.2}) {
      for (double along : {0.8, 2.1, 3.3}) {
        const Vec3 p =
            along * t + rho * (std::cos(angle) * u + std::sin(angle) * v);
        EXPECT_NEAR(face->Value(p), radius - rho, 1e-9);
        const Vec3 p_z = m.transpose() * p;  // in the axis frame
        EXPECT_NEAR(face->Value(p), along_z->Value(p_z), 1e-12);
        EXPECT_LE((face->Gradient(p) - m * along_z->Gradient(p_z)).norm(),
                  1e-12);
        EXPECT_LE((face->Hessian(p) - m * along_z->Hessian(p_z) * m.transpose())
                      .norm(),
                  1e-9);
        Vec3 q, q_z;
        ASSERT_TRUE(face->NearestSurfacePoint(p, &q));
        ASSERT_TRUE(along_z->NearestSurfacePoint(p_z, &q_z));
        EXPECT_LE((q - m * q_z).norm(), 1e-9);
        ++n;
      }
    }
  }
  EXPECT_EQ(n, 60);
  // Closed by the section planes: the root and tip faces are planes normal
  // to the axis.
  const auto solid = MakeBladeSolid(b, 0.1, 0.9, "solid");
  EXPECT_LE((solid->face(1).Gradient(Vec3::Zero()) - t).norm(), 1e-12);
  EXPECT_LE((solid->face(2).Gradient(Vec3::Zero()) + t).norm(), 1e-12);
  EXPECT_NEAR(solid->face(1).Value(Vec3::Zero()),
              -0.1 * Vec3(0.6, -0.4, length).norm(), 1e-12 * length);
}

// Surface coordinates on a tilted blade: the point of section s whose
// in-plane chord coordinate is x_c.
TEST(BladeTilt, SurfaceCoordinatesAreInTheSectionPlane) {
  const auto solid = MakeBladeSolid(TiltedNacaBlade(), 0.1, 0.9, "solid");
  const auto& face = dynamic_cast<const BladeLoftFace&>(solid->face(0));
  const BladeSurface& S = face.surface();
  for (double s : {0.1, 0.5, 0.9}) {
    for (double x_c : {0.0, 0.3, 1.0}) {
      const nlohmann::json c = {{"s", s}, {"side", "pressure"}, {"x_c", x_c}};
      const Vec3 p = BladeSurfacePoint(*solid, c, "goal");
      EXPECT_NEAR(face.Value(p), 0.0, 1e-12);
      EXPECT_LE(solid->BoundaryDistance(p), 1e-9);
      const BladeSurface::Frame f = S.SpanFrame(s);
      EXPECT_NEAR(S.Normal(f).dot(p - S.Axis(f)), 0.0, 1e-12);
      const Vec2 r = S.InPlane(f, p) / f.chord.v;
      const double x_a = f.sin_t * r.x() + f.cos_t * r.y() + f.pitch_axis.v;
      EXPECT_NEAR(x_a, x_c, 1e-12);
    }
  }
}

// windIO 1.x keeps WISDEM's sections in planes z = z(s), closed by planes
// z = const, although IEA-3.4's reference axis is prebent.
TEST(BladeTilt, WindIo1SectionsStayInPlanesOfConstantZ) {
  const BladeOuterShape b =
      ReadWindioBlade(std::string(BLADEPATH_SOURCE_DIR) +
                      "/problems/blades/windio/IEA-3.4-130-RWT.windIO1.yaml");
  ASSERT_EQ(b.windio_major, 1);
  const auto solid = MakeBladeSolid(b, 0.2, 0.8, "solid");
  const auto& face = dynamic_cast<const BladeLoftFace&>(solid->face(0));
  const BladeSurface& S = face.surface();
  EXPECT_FALSE(S.tilted());
  for (double s : {0.2, 0.55, 0.8}) {
    const double z = S.Z(s).v;
    for (double phi : {0.4, M_PI, 5.0}) {
      EXPECT_EQ(face.SurfacePoint(phi, s).z(), z);
    }
  }
  EXPECT_EQ(solid->face(1).Gradient(Vec3::Zero()), Vec3(0, 0, 1));
  EXPECT_EQ(solid->face(2).Gradient(Vec3::Zero()), Vec3(0, 0, -1));
  EXPECT_EQ(solid->face(1).Value(Vec3::Zero()), -S.Z(0.2).v);
  EXPECT_EQ(solid->face(2).Value(Vec3::Zero()), S.Z(0.8).v);
}

// The nearest point search reuses the section span and in-plane nearest
// point of a jet kept for the same point (F evaluated there first, as an
// inside test does): the same bits as the search that computes them, on a
// tilted and an untilted loft, near the trailing edge and the nose, on both
// sides, inside and outside, and far past the tip.
TEST(BladeTilt, NearestPointIsTheSameWithTheJetOfItsPointKept) {
  const BladeOuterShape iea34 =
      ReadWindioBlade(std::string(BLADEPATH_SOURCE_DIR) +
                      "/problems/blades/windio/IEA-3.4-130-RWT.windIO1.yaml");
  for (const BladeOuterShape& b : {TiltedNacaBlade(), iea34}) {
    const auto solid = MakeBladeSolid(b, 0.1, 0.9, "solid");
    const Face& face = solid->face(0);
    std::vector<Vec3> points;
    for (double s : {0.1, 0.5, 0.9}) {
      for (const char* side : {"suction", "pressure"}) {
        for (double x_c : {0.0, 0.01, 0.5, 1.0}) {
          const nlohmann::json c = {{"s", s}, {"side", side}, {"x_c", x_c}};
          const Vec3 p = BladeSurfacePoint(*solid, c, "goal");
          const double h = 0.01 * solid->bounding_box().Diagonal();
          for (const Vec3& d : {Vec3(h, 0, 0), Vec3(-h, 0, 0), Vec3(0, h, 0),
                                Vec3(0, -h, 0), Vec3(0, 0, 3 * h)}) {
            points.push_back(p + d);
          }
        }
      }
    }
    points.push_back(solid->bounding_box().max +
                     Vec3(0, 0, solid->bounding_box().Diagonal()));
    int inside = 0;
    for (const Vec3& p : points) inside += face.Value(p) > 0.0;
    EXPECT_GT(inside, 10);
    // Each thread starts with no jets kept.
    std::vector<Vec3> fresh(points.size()), kept(points.size());
    std::thread([&] {
      for (size_t k = 0; k < points.size(); ++k) {
        ASSERT_TRUE(face.NearestSurfacePoint(points[k], &fresh[k]));
      }
    }).join();
    std::thread([&] {
      for (size_t k = 0; k < points.size(); ++k) {
        face.Value(points[k]);
        ASSERT_TRUE(face.NearestSurfacePoint(points[k], &kept[k]));
      }
    }).join();
    for (size_t k = 0; k < points.size(); ++k) {
      EXPECT_EQ(fresh[k], kept[k]) << k;
    }
  }
}

}  // namespace
}  // namespace bladepath
