// windIO 1.x's chord-wise blend on IEA-15 1.x (docs/blades.md, "Sections"):
// between SNL-FFA-W3-500 (s = 0.15) and FFA-W3-360 (s = 0.245), two blunt
// airfoils whose sides meet their closing segments near 90 degrees, every
// section's trailing-edge corners lie between the two airfoils' own. PCHIP
// per knot gave knot 0 weights of its own (the root circle's y = 0 at x = 1
// enters its slopes in r) and a 13.35 degree corner at s = 0.174.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "problems/blade/blade_curvature.h"
#include "problems/blade/windio.h"
#include "tests/problems/blade/blade_examples.h"
#include "tests/problems/blade/windio_test_util.h"

namespace bladepath {
namespace {

TEST(WindioChordwiseBlend, TransitionCornersBetweenTheAirfoils) {
  const auto loft = testing::Loft(ReadWindioBlade(
      testing::Data("problems/blades/windio/IEA-15-240-RWT.windIO1.yaml")));
  const CurvatureLattice lattice;
  const TrailingEdgeCorners a =
      TrailingEdgeCornersOf(*loft, 0.15, 0.15, lattice);
  const TrailingEdgeCorners b =
      TrailingEdgeCornersOf(*loft, 0.246, 0.246, lattice);
  ASSERT_EQ(a.stations, 1);
  ASSERT_EQ(b.stations, 1);
  const double lo = std::min(a.angle_min, b.angle_min);
  const double hi = std::max(a.angle_max, b.angle_max);
  std::printf("corners: s = 0.15 %.2f-%.2f, s = 0.246 %.2f-%.2f deg\n",
              a.angle_min, a.angle_max, b.angle_min, b.angle_max);
  const TrailingEdgeCorners c =
      TrailingEdgeCornersOf(*loft, 0.15, 0.246, lattice);
  std::printf("between: %.2f-%.2f deg (sharpest at s = %.3f), %d stations\n",
              c.angle_min, c.angle_max, c.s_angle_min, c.stations);
  EXPECT_FALSE(c.sharp_somewhere);
  // 1 degree: each corner's own secant reading (blade_curvature.h).
  EXPECT_GE(c.angle_min, lo - 1.0) << "at s = " << c.s_angle_min;
  EXPECT_LE(c.angle_max, hi + 1.0);
}

}  // namespace
}  // namespace bladepath
