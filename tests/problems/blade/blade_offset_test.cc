// windIO 2.x's chord-normal section offset (section_offset_x, step 4 of its
// lofting procedure): read as a chord fraction, it moves each section along
// its chord normal towards the suction side, and the section's span
// derivatives carry it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "problems/blade/blade_surface.h"
#include "problems/blade/windio.h"
#include "tests/test_paths.h"

namespace bladepath {
namespace {

using Vec2 = Eigen::Vector2d;

std::string Minimal2() {
  std::ifstream in(std::string(BLADEPATH_SOURCE_DIR) +
                   "/tests/data/windio_minimal2.yaml");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The minimal windIO 2.x blade with `section_offset_x` = `values` on a grid
// of [0, 1] (none if empty).
BladeOuterShape WithOffset(const std::string& values) {
  std::string text = Minimal2();
  if (!values.empty()) {
    const std::string at = "      rthick:\n";
    const size_t i = text.find(at);
    EXPECT_NE(i, std::string::npos);
    text.insert(i,
                "      section_offset_x:\n        grid: [0.0, 1.0]\n"
                "        values: " +
                    values + "\n");
  }
  return ParseWindioBlade(text, "offset");
}

TEST(BladeOffset, ReadAsAChordFraction) {
  const BladeOuterShape plain = WithOffset("");
  EXPECT_TRUE(plain.normal_offset.grid.empty());
  const BladeOuterShape b = WithOffset("[0.3, 0.1]");
  ASSERT_EQ(b.normal_offset.grid, b.chord.grid);
  ASSERT_EQ(b.normal_offset.values.size(), b.chord.values.size());
  for (size_t i = 0; i < b.chord.grid.size(); ++i) {
    // PCHIP through two points is the straight line.
    const double offset = 0.3 + (0.1 - 0.3) * b.chord.grid[i];
    EXPECT_NEAR(b.normal_offset.values[i], offset / b.chord.values[i], 1e-15);
  }
}

TEST(BladeOffset, MovesSectionsAlongTheChordNormal) {
  const double offset = 0.1;  // m, towards the suction side
  const BladeSurface plain(WithOffset(""), "plain");
  const BladeSurface moved(WithOffset("[0.1, 0.1]"), "moved");
  // At the chord's grid points, where the offset over the chord that the
  // reader forms is exact (between them both are interpolated).
  for (double s : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    const BladeSurface::Frame f = plain.SpanFrame(s);
    // The chord from leading to trailing edge, and its normal towards the
    // suction side (docs/blades.md, "Frame").
    const Vec2 chord(std::sin(f.twist.v), std::cos(f.twist.v));
    const Vec2 normal(std::cos(f.twist.v), -std::sin(f.twist.v));
    for (double phi : {0.1, 1.7, M_PI, 4.4, 6.2}) {
      const Vec2 d = moved.Eval(phi, s).p - plain.Eval(phi, s).p;
      EXPECT_NEAR(d.dot(chord), 0.0, 1e-12) << s << " " << phi;
      EXPECT_NEAR(d.dot(normal), offset, 1e-12) << s << " " << phi;
    }
  }
}

TEST(BladeOffset, SpanDerivativesCarryIt) {
  // An offset that varies along the span, so it has span derivatives.
  const BladeSurface surface(WithOffset("[0.0, 0.4]"), "offset");
  const double h = 1e-4;
  for (double s : {0.2, 0.45, 0.8}) {
    for (double phi : {0.3, 2.0, 3.5, 5.9}) {
      const BladeSurface::Section c = surface.Eval(phi, s);
      const BladeSurface::Section up = surface.Eval(phi, s + h);
      const BladeSurface::Section down = surface.Eval(phi, s - h);
      const Vec2 p_s = (up.p - down.p) / (2.0 * h);
      const Vec2 p_ss = (up.p - 2.0 * c.p + down.p) / (h * h);
      const Vec2 p_fs = (up.p_f - down.p_f) / (2.0 * h);
      EXPECT_LE((c.p_s - p_s).norm(), 1e-6 * (1.0 + c.p_s.norm()));
      EXPECT_LE((c.p_ss - p_ss).norm(), 1e-3 * (1.0 + c.p_ss.norm()));
      EXPECT_LE((c.p_fs - p_fs).norm(), 1e-6 * (1.0 + c.p_fs.norm()));
    }
  }
}

}  // namespace
}  // namespace bladepath
