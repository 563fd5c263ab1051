// Fits of the paper's idealised parts: each recovers the part that the
// samples were taken from, with a fit error at round-off.
#include "problems/blade/part_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "problems/solid.h"

namespace bladepath {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Splits a closed curve sampled at angles 0..2 pi into two sides.
SurfaceSection Section(double z, int n, double centre_x, double centre_y,
                       double a, double b, double rotation) {
  SurfaceSection s;
  for (int i = 0; i <= n; ++i) {
    const double t = kPi * i / n;
    for (int side = 0; side < 2; ++side) {
      const double angle = side == 0 ? kPi - t : kPi + t;
      const double u = a * std::cos(angle), v = b * std::sin(angle);
      const Vec3 p(centre_x + std::cos(rotation) * u - std::sin(rotation) * v,
                   centre_y + std::sin(rotation) * u + std::cos(rotation) * v,
                   z);
      (side == 0 ? s.suction : s.pressure).push_back(p);
    }
  }
  return s;
}

TEST(PartFit, RootCylinderRecoversCentreAndRadius) {
  std::vector<SurfaceSection> sections;
  for (int k = 0; k <= 4; ++k) {
    sections.push_back(Section(10.0 + k, 30, 0.3, -0.2, 2.6, 2.6, 0.0));
  }
  const FittedPart part = FitRootCylinder(sections);
  EXPECT_NEAR(part.fitted["radius"].get<double>(), 2.6, 1e-10);
  EXPECT_NEAR(part.fitted["centre"][0].get<double>(), 0.3, 1e-10);
  EXPECT_LT(part.max_error, 1e-9);
  EXPECT_EQ(part.samples, 5 * 2 * 31);
}

TEST(PartFit, MiddleBandRecoversTheCamberedSegment) {
  // problems/middle.json's section: suction arc through (+-1, 0) rising
  // 0.3; pressure side concave through (+-1, -0.12), 0.06 higher mid-chord.
  const double yc = (0.09 - 1.0) / 0.6, rs = 0.3 - yc;
  const double yp = -(1.0 + 0.0144 - 0.0036) / 0.12, rp = -0.06 - yp;
  std::vector<SurfaceSection> sections;
  for (int k = 0; k <= 3; ++k) {
    SurfaceSection s;
    for (int i = 0; i <= 40; ++i) {
      const double x = -1.0 + i / 20.0;
      s.suction.emplace_back(x, yc + std::sqrt(rs * rs - x * x), k);
      s.pressure.emplace_back(x, yp + std::sqrt(rp * rp - x * x), k);
    }
    sections.push_back(s);
  }
  const FittedPart part = FitMiddleBand(sections);
  EXPECT_NEAR(part.fitted["suction"]["radius"].get<double>(), rs, 1e-9);
  EXPECT_NEAR(part.fitted["pressure"]["radius"].get<double>(), rp, 1e-7);
  EXPECT_EQ(part.fitted["pressure_form"], "concave");
  EXPECT_LT(part.max_error, 1e-9);
  // The same solid as the cambered_segment type, point by point.
  const auto fitted = MakeSolid(part.solid);
  const auto exact = MakeSolid({{"type", "cambered_segment"},
                                {"chord", 2.0},
                                {"suction_rise", 0.3},
                                {"pressure_drop", 0.12},
                                {"pressure_sag", 0.06},
                                {"z_min", 0.0},
                                {"z_max", 3.0}});
  const Vec3 offset(part.fitted["offset"][0], part.fitted["offset"][1],
                    part.fitted["offset"][2]);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-1.2, 1.2), uy(-0.2, 0.4),
      uz(-0.5, 3.5);
  int disagree = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(ux(rng), uy(rng), uz(rng));
    if (exact->BoundaryDistance(p) < 1e-9) continue;
    disagree += exact->Inside(p) != fitted->Inside(p - offset);
  }
  EXPECT_EQ(disagree, 0);
}

TEST(PartFit, TipConeRecoversTheEllipticCone) {
  const double a = 0.6, b = 0.1, apex = 6.0, rotation = 0.4;
  std::vector<SurfaceSection> sections;
  for (int k = 0; k <= 7; ++k) {
    const double z = 0.5 * k;
    const double scale = 1.0 - z / apex;
    sections.push_back(
        Section(z, 30, 1.0, -0.5, a * scale, b * scale, rotation));
  }
  const FittedPart part = FitTipCone(sections);
  EXPECT_NEAR(part.fitted["semi_axis_a"].get<double>(), a, 1e-9);
  EXPECT_NEAR(part.fitted["semi_axis_b"].get<double>(), b, 1e-9);
  EXPECT_NEAR(part.fitted["apex_z"].get<double>(), apex, 1e-9);
  EXPECT_NEAR(part.fitted["chord_direction"][1].get<double>(),
              std::sin(rotation), 1e-9);
  EXPECT_LT(part.max_error, 1e-9);
}

TEST(PartFit, TipSectionsThatDoNotTaperAreRejected) {
  std::vector<SurfaceSection> sections;
  for (int k = 0; k <= 3; ++k) {
    sections.push_back(Section(k, 20, 0.0, 0.0, 0.6, 0.1, 0.0));
  }
  EXPECT_THROW(FitTipCone(sections), InputError);
}

}  // namespace
}  // namespace bladepath
