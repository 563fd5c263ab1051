// The foot and clearance sets screen their rows on worker threads
// (problems/parallel.h): the rows kept must be those the serial definition
// gives, footprint by footprint and sample by sample.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "problems/problem.h"
#include "solvers/constraints/clearance.h"
#include "solvers/constraints/foot.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

constexpr double kFootRadius = 0.05;
constexpr double kFootTolerance = 0.002;
constexpr double kClearance = 0.02;

// IEA-15 across its trailing edge: 50 footprints on the line from start to
// goal, each moved onto the blade, where the sides' footprints screen below
// the pruning fraction, and every seventh one on the blunt edge itself
// (foot_test.cc's), whose disc overhangs both sides.
struct Case {
  Problem problem;
  Path path;
};
const Case& AcrossTheEdge() {
  static const Case c = [] {
    Case out{LoadProblem(testing::SourcePath(
                 "problems/robot/iea15-round-trailing-edge.json")),
             Path(50, 3)};
    for (int i = 0; i < out.path.rows(); ++i) {
      const double u = static_cast<double>(i) / (out.path.rows() - 1);
      const Vec3 p = (1.0 - u) * out.problem.start + u * out.problem.goal;
      out.path.row(i) = out.problem.solid->ProjectOntoBoundary(p).transpose();
      if (i % 7 == 3) {
        out.path.row(i) << -0.029677265003857659, 2.8887297445218194,
            60.620154373665201;
      }
    }
    return out;
  }();
  return c;
}

TEST(SetWorkers, FootRowsAreTheFootprintsWhoseScreenIsNotBelowTheFraction) {
  const Case& c = AcrossTheEdge();
  const constraints::FootSet set(*c.problem.solid, c.path, kFootRadius,
                                 kFootTolerance, /*prune=*/true);
  const std::vector<int> choices = set.choices();
  ASSERT_EQ(choices.size(), static_cast<size_t>(c.path.rows()));
  int kept = 0, pruned = 0;
  for (int i = 1; i + 1 < c.path.rows(); ++i) {
    const bool row = !(set.Screen(c.path.row(i).transpose()) <
                       constraints::kFootPruneFraction * kFootTolerance);
    EXPECT_EQ(choices[i] >= 0, row) << "footprint " << i;
    (row ? kept : pruned) += 1;
  }
  // Both kinds, so that a worker's share of either would show.
  EXPECT_GT(kept, 0);
  EXPECT_GT(pruned, 8);
}

TEST(SetWorkers, ClearanceRowsAreTheSamplesAtLeastTheFractionDeep) {
  const Case& c = AcrossTheEdge();
  const Solid& solid = *c.problem.solid;
  const constraints::ClearanceSet set(solid, c.path, kClearance,
                                      /*prune=*/true);
  const std::vector<int> choices = set.choices();
  const int steps = static_cast<int>(c.path.rows()) - 1;
  ASSERT_EQ(choices.size(), static_cast<size_t>(3 * steps));
  int kept = 0;
  for (int i = 0; i < steps; ++i) {
    for (int k = 0; k < 3; ++k) {
      const double t = constraints::kClearanceSamples[k];
      const Vec3 q = (1.0 - t) * c.path.row(i).transpose() +
                     t * c.path.row(i + 1).transpose();
      int best = 0;
      double best_depth = std::numeric_limits<double>::infinity();
      for (int m = 0; m < solid.num_faces(); ++m) {
        const Face& f = solid.face(m);
        const double depth = f.Value(q) / f.Gradient(q).norm();
        if (depth < best_depth) {
          best_depth = depth;
          best = m;
        }
      }
      const bool row = best_depth >= constraints::kPruneFraction * kClearance;
      EXPECT_EQ(choices[3 * i + k], row ? best : -1)
          << "step " << i << " sample " << k;
      kept += row;
    }
  }
  EXPECT_GT(kept, 0);
  EXPECT_LT(kept, 3 * steps);
}

}  // namespace
}  // namespace bladepath
