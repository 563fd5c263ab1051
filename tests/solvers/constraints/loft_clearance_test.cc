// The clearance set's sampled rows on a lofted blade (clearance.h): Ipopt's
// row near its bound holds the deepest point of its third of the chord,
// Ceres's the fixed sample. On chords across the IEA-15 trailing edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "problems/problem.h"
#include "solvers/constraints/clearance.h"
#include "tests/solvers/constraints/row_differences.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

constexpr double kClearance = 0.02;

// F - c |grad F| of `face` at (1 - t) a + t b: a sampled row's value there.
double RowAt(const Face& face, const Vec3& a, const Vec3& b, double t) {
  const Vec3 q = (1.0 - t) * a + t * b;
  return face.Value(q) - kClearance * face.Gradient(q).norm();
}

// Footprints 30, 31, 33 and 34 of Ipopt's plan across the IEA-15 trailing
// edge with a 20 mm foot (N = 56), on the blade: without footprint 32, on
// the blunt edge, the middle step runs over both corners.
struct Chords {
  Problem problem;
  Path path;
};
Chords AcrossTheEdge() {
  Chords c{LoadProblem(testing::SourcePath(
               "problems/robot/iea15-round-trailing-edge.json")),
           Path(4, 3)};
  c.path << 0.011583529297894532, 2.79304696252537, 60.456467373681946,
      -0.0012862580349641568, 2.8435507987698436, 60.52126195730186,
      -0.060688380258168667, 2.8317199513443243, 60.646332779228239,
      -0.05781726778203454, 2.7773791211406667, 60.708556079347552;
  return c;
}

TEST(LoftClearance, IpoptsRowHoldsTheDeepestPointOfItsThird) {
  const Chords c = AcrossTheEdge();
  const Solid& solid = *c.problem.solid;
  const int steps = static_cast<int>(c.path.rows()) - 1;
  const std::vector<int> all(3 * steps, 0);
  const constraints::ClearanceSet ipopt(solid, c.path, kClearance,
                                        /*prune=*/true, &all);
  const constraints::ClearanceSet ceres(solid, c.path, kClearance);
  ASSERT_EQ(ipopt.num_rows(), 3 * steps);
  ASSERT_EQ(ceres.num_rows(), 3 * steps);
  int refined = 0, deeper = 0;
  for (int row = 0; row < ipopt.num_rows(); ++row) {
    const int i = ipopt.first_waypoint(row);
    const int k = row % 3;
    const Vec3 pts[2] = {c.path.row(i).transpose(),
                         c.path.row(i + 1).transpose()};
    const Face& face = solid.face(ipopt.face(row));
    const double t0 = constraints::kClearanceSamples[k];
    const double fixed = RowAt(face, pts[0], pts[1], t0);
    const double v = ipopt.Evaluate(row, pts, false).value;
    // Ceres's row is the fixed sample's, bit for bit.
    EXPECT_EQ(ceres.Evaluate(row, pts, false).value, fixed) << "row " << row;
    const Vec3 q0 = (1.0 - t0) * pts[0] + t0 * pts[1];
    const double depth = face.Value(q0) / face.Gradient(q0).norm();
    if (depth < 0.5 * kClearance) {
      EXPECT_EQ(v, fixed) << "row " << row;
      continue;
    }
    ++refined;
    // At least as deep as every point of its third, on a grid of 300.
    double grid = -1e300;
    for (int s = 0; s <= 300; ++s) {
      grid = std::max(grid, RowAt(face, pts[0], pts[1], (k + s / 300.0) / 3));
    }
    EXPECT_GE(v, fixed) << "row " << row;
    EXPECT_GE(v, grid - 1e-12) << "row " << row;
    deeper += v > fixed + 1e-6;
    // The envelope theorem's gradient: that of the value at its t*.
    testing::ExpectRowGradient(ipopt, row, pts, 1e-6, 1e-6);
  }
  // The middle step runs over the edge: rows near their bound, and deepest
  // away from the fixed samples, so the refinement is what this tests.
  EXPECT_GE(refined, 2);
  EXPECT_GE(deeper, 1);
}

}  // namespace
}  // namespace bladepath
