// IEA-15 2.0's middle-region suction k_min under --refine 8 (-0.45 1/m at
// x_c 0.9896, docs/blades.md "Curvature") is FFA-W3-301's own data: a prism
// of that airfoil alone, at the blade's chord there, reads it; with the
// airfoil's first three y (printed to 4 decimals, the rest to 8) replaced by
// the quadratic in x through the next five points, the series converges.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <string>
#include <vector>

#include "problems/blade/blade_curvature.h"
#include "problems/blade/windio.h"
#include "tests/problems/blade/blade_examples.h"
#include "tests/problems/blade/windio_test_util.h"

namespace bladepath {
namespace {

// Suction-side k_min (1/m) of a prism of `a` at lattice refinements 1, 2, 4, 8.
std::vector<double> SuctionKMin(const AirfoilShape& a, double chord) {
  const auto loft = testing::Loft(testing::Prism(a, chord, 2));
  std::vector<double> k;
  for (int n : {1, 2, 4, 8}) {
    CurvatureLattice l;
    l.points_per_side = 48 * n;
    const auto sides = SideCurvatures(*loft, 0.45, 0.55, l);
    k.push_back(sides[0].min.k);
    std::printf("N = %d: suction k_min %.4f 1/m at x_c %.4f\n", n, k.back(),
                sides[0].min.x_c);
  }
  return k;
}

TEST(WindioSectionData, Ffa301SuctionKMinIsItsFirstThreePoints) {
  const BladeOuterShape blade = ReadWindioBlade(
      testing::Data("problems/blades/windio/IEA-15-240-RWT.windIO2.yaml"));
  const double chord = BladeSurface(blade, "blade").SpanFrame(0.441).chord.v;
  const AirfoilShape* given = nullptr;
  for (const AirfoilShape& a : blade.airfoils) {
    if (a.name == "FFA-W3-301") given = &a;
  }
  ASSERT_NE(given, nullptr);
  ASSERT_EQ(given->y[1], 0.0092);  // the 4-decimal points this is about
  const std::vector<double> as_given = SuctionKMin(*given, chord);

  AirfoilShape refit = *given;
  Eigen::Matrix<double, 5, 3> m;
  Eigen::Matrix<double, 5, 1> y;
  for (int i = 0; i < 5; ++i) {
    const double x = refit.x[3 + i];
    m.row(i) << 1.0, x, x * x;
    y[i] = refit.y[3 + i];
  }
  const Eigen::Vector3d c = m.colPivHouseholderQr().solve(y);
  for (int i = 0; i < 3; ++i) {
    const double x = refit.x[i];
    refit.y[i] = c[0] + c[1] * x + c[2] * x * x;
  }
  const std::vector<double> smooth = SuctionKMin(refit, chord);

  // As given, the finest lattice finds the dip the coarse ones miss.
  EXPECT_LT(as_given[3], -0.3);
  EXPECT_GT(as_given[0], -0.1);
  // Refitted, the last doubling moves k_min by under 0.02 1/m.
  EXPECT_GT(smooth[3], -0.1);
  EXPECT_NEAR(smooth[3], smooth[2], 0.02);
}

}  // namespace
}  // namespace bladepath
