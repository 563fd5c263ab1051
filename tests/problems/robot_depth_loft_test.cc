// BoundedChordDepth (problems/robot_depth.h) on the lofted IEA-15 blade:
// never below dense sampling, within its tolerance of it, and deeper than
// the sampler it replaced where a chord dips in between that one's samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "problems/blade/blade_loft.h"
#include "problems/problem.h"
#include "problems/robot_depth.h"
#include "problems/robot_metrics.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

struct Loft {
  Problem problem;
  const BladeLoftFace* face = nullptr;
};

// The span [0.45, 0.6] round the trailing edge: its solid and loft face.
const Loft& TrailingEdge() {
  static const Loft loft = [] {
    Loft l;
    l.problem = LoadProblem(
        testing::SourcePath("problems/robot/iea15-round-trailing-edge.json"));
    l.face = dynamic_cast<const BladeLoftFace*>(&l.problem.solid->face(0));
    return l;
  }();
  return loft;
}

constexpr int kDense = 100000;

double DenseMax(const Solid& solid, const Vec3& a, const Vec3& b) {
  double dense = 0.0;
  for (int k = 0; k <= kDense; ++k) {
    const double t = static_cast<double>(k) / kDense;
    dense = std::max(dense, solid.Penetration(a + t * (b - a)));
  }
  return dense;
}

// The metric before BoundedChordDepth: 33 even samples, then 40 golden
// section steps in the bracket about the deepest (an estimate from below).
double OldSampledDepth(const Solid& solid, const Vec3& a, const Vec3& b) {
  const auto depth = [&](double t) {
    return solid.Penetration(a + t * (b - a));
  };
  constexpr int n = 32;
  double best = 0.0;
  int best_i = -1;
  for (int i = 0; i <= n; ++i) {
    const double f = depth(static_cast<double>(i) / n);
    if (f > best) {
      best = f;
      best_i = i;
    }
  }
  if (best_i < 0) return 0.0;
  double lo = std::max(0, best_i - 1) / double{n};
  double hi = std::min(n, best_i + 1) / double{n};
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = depth(x1), f2 = depth(x2);
  best = std::max({best, f1, f2});
  for (int k = 0; k < 40; ++k) {
    if (f1 >= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = depth(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = depth(x2);
    }
    best = std::max({best, f1, f2});
  }
  return best;
}

// A 1 m chord across the suction side's trailing-edge corner at section s,
// `cut` in from the corner along its bisector and square to it: its inside
// stretch (about twice the cut for a corner near 90 degrees, under one
// spacing of the old sampler's 33 points) centred between two of them.
void AcrossTheCorner(double s, double cut, Vec3* a, Vec3* b) {
  const BladeLoftFace& face = *TrailingEdge().face;
  const Vec3 corner = face.SurfacePoint(0.0, s);
  const Vec3 side = (face.SurfacePoint(0.02, s) - corner).normalized();
  const Vec3 edge = (face.SurfacePoint(2.0 * M_PI, s) - corner).normalized();
  const Vec3 in = (side + edge).normalized();
  const Vec3 u = (side - edge).normalized();
  const Vec3 mid = corner + cut * in;
  const double t_mid = 16.5 / 32.0;
  *a = mid - t_mid * u;
  *b = mid + (1.0 - t_mid) * u;
}

// Dense sampling never beats the bound, which lies within the tolerance
// (and the samples' spacing: the depth is 1-Lipschitz) of their maximum.
TEST(BoundedChordDepth, BoundsDenseSamplingOnTheLoft) {
  const Loft& loft = TrailingEdge();
  const Solid& solid = *loft.problem.solid;
  const BladeLoftFace& face = *loft.face;
  std::vector<std::pair<Vec3, Vec3>> chords;
  Vec3 a, b;
  AcrossTheCorner(0.52, 0.005, &a, &b);
  chords.push_back({a, b});
  // Steps over the nose, 0.17 and 0.40 m long, 1.6 and 9.3 cm deep.
  chords.push_back({face.SurfacePoint(M_PI - 0.15, 0.5),
                    face.SurfacePoint(M_PI + 0.1, 0.5)});
  chords.push_back(
      {face.SurfacePoint(M_PI - 0.3, 0.5), face.SurfacePoint(M_PI + 0.3, 0.5)});
  int deep = 0;
  for (size_t i = 0; i < chords.size(); ++i) {
    const auto& [p, q] = chords[i];
    const ChordDepth cd = BoundedChordDepth(solid, p, q);
    const double dense = DenseMax(solid, p, q);
    deep += dense > 1e-3;
    EXPECT_TRUE(cd.converged) << i;
    EXPECT_LE(dense, cd.depth) << i;
    EXPECT_LE(cd.lower, dense + (q - p).norm() / kDense) << i;
    EXPECT_LE(cd.depth - dense,
              kBoundedChordDepthTolerance + (q - p).norm() / kDense + 1e-9)
        << i;
    EXPECT_LE(cd.samples, kBoundedChordDepthMaxSamples) << i;
  }
  EXPECT_EQ(deep, 3);
}

// Where a chord runs shallow, h deep, a sample's bound |p(t) - q_k| grows
// as (t - t_k)^2 |b - a|^2 / (2 h) while the depth hardly changes: the
// sample cap stops the refinement first, the answer still an upper bound.
// A step along the suction side (0.19 m, 0.073 mm deep) and one between the
// suction and pressure sides, parallel to the flat trailing edge 0.88 mm in.
TEST(BoundedChordDepth, ShallowChordsStopAtTheCap) {
  const Loft& loft = TrailingEdge();
  const Solid& solid = *loft.problem.solid;
  const BladeLoftFace& face = *loft.face;
  const std::pair<Vec3, Vec3> chords[] = {
      {face.SurfacePoint(1.0, 0.5), face.SurfacePoint(1.1, 0.5)},
      {face.SurfacePoint(0.03, 0.55),
       face.SurfacePoint(2.0 * M_PI - 0.03, 0.551)}};
  for (const auto& [p, q] : chords) {
    const ChordDepth cd = BoundedChordDepth(solid, p, q);
    const double dense = DenseMax(solid, p, q);
    EXPECT_GT(dense, 5e-5);
    EXPECT_LE(dense, cd.depth);
    EXPECT_LE(cd.lower, dense + (q - p).norm() / kDense);
    EXPECT_FALSE(cd.converged);
    EXPECT_EQ(cd.samples, kBoundedChordDepthMaxSamples);
  }
}

// The old 33 samples all miss the corner and report 0; the bound finds its
// depth.
TEST(BoundedChordDepth, FindsADipTheOldSamplesMissed) {
  const Solid& solid = *TrailingEdge().problem.solid;
  Vec3 a, b;
  AcrossTheCorner(0.52, 0.005, &a, &b);
  const double dense = DenseMax(solid, a, b);
  const double old = OldSampledDepth(solid, a, b);
  EXPECT_GT(dense, 1e-3);
  EXPECT_LT(old, dense - 1e3 * kBoundedChordDepthTolerance);
  EXPECT_GE(SegmentDepth(solid, a, b), dense);
}

// A step 0.3 m off the suction side, parallel to it: the samples' balls
// free of S cover it at once.
TEST(BoundedChordDepth, OutsideTheLoftIsZero) {
  const Loft& loft = TrailingEdge();
  const BladeLoftFace& face = *loft.face;
  const Vec3 p = face.SurfacePoint(1.0, 0.5), q = face.SurfacePoint(1.1, 0.5);
  const Vec3 n = OutwardNormal(*loft.problem.solid, 0.5 * (p + q));
  const ChordDepth cd =
      BoundedChordDepth(*loft.problem.solid, p + 0.3 * n, q + 0.3 * n);
  EXPECT_LE(cd.depth, kBoundedChordDepthTolerance);
  EXPECT_EQ(cd.lower, 0.0);
  EXPECT_EQ(cd.samples, kBoundedChordDepthFirstPieces + 1);
}

}  // namespace
}  // namespace bladepath
