#pragma once

#include <vector>

#include "problems/solid.h"
#include "solvers/constraints/constraint_set.h"

namespace bladepath::constraints {

// The robot's clearance: how deep a step's chord may run inside the solid.
//
// On a solid of quadric faces (AllQuadricFaces), one row per step i, the
// metric's own chord depth (problems/robot_depth.h):
//   g = QuadricChordDepth(P_i, P_{i+1}).depth - clearance <= 0,
// so a path keeps the rows exactly when max_segment_depth keeps the
// clearance. Its gradient is the envelope theorem's at the deepest point
// q = p(t*): with one face a nearest there, d(dist_a)/dq = n_a, the unit
// vector from a's nearest surface point to q, times (1 - t*, t*) for the two
// waypoints; where two faces a, b tie (a chord across an edge: one distance
// rising along the chord at rate s_a = n_a . (P_{i+1} - P_i), the other
// falling), t* moves with the waypoints to keep them equal and the gradient
// is (s_a G_b - s_b G_a) / (s_a - s_b), G_m the one-face gradient. The
// Hessian is left zero, a Gauss-Newton row like the foot's (foot.h): the
// distance's second derivatives need each face's shape operator. Without
// `prune` (Ceres, a penalty zero inside the bound) the branch and bound stops
// once its bound is within the clearance, and no gradient is taken there.
//
// On other solids (the lofted blade), sampled: for each step and each t in
// kClearanceSamples, the point q = (1 - t) P_i + t P_{i+1} must lie at most
// `clearance` deep inside face a, the face of smallest F / |grad F| at q on
// the path the set is built from (outside, the face q is most outside of):
//   g = F_a(q) - clearance |grad F_a(q)| <= 0,
// i.e. F_a / |grad F_a| <= clearance, the first-order distance to face a,
// Hessian exact up to the face's third derivatives. With `prune` (Ipopt) a
// row whose point is at least kPruneFraction x clearance deep holds instead
// the largest g over its third of the chord (t in [k/3, (k+1)/3], golden
// section): a chord over an edge is deepest between the fixed points. Its
// gradient is the envelope theorem's at that t*, or, where t* is a kink
// (the in-plane nearest point jumps between the edge's sides), the tie's,
// as for two faces above. max_segment_depth, an upper bound on every
// chord's depth there too (BoundedChordDepth), judges.
// Without `prune` (Ceres) a row inside its bound is returned with a zero
// gradient, and reused while its sample point has moved less than half its
// margin clearance - F / |grad F| (that depth moves about as fast as the
// point): the penalty is zero there either way.
//
// With `prune`, a step (exact) or sample (sampled) whose depth at the path
// is below kPruneFraction x clearance gets no row; choices() marks it -1, so
// a solver that rebuilds the set (Ipopt's outer loop) goes on while a pruned
// one comes near its bound. One with a row in `keep` (a previous build's
// choices()) keeps it, so that the rows only grow and the rebuilding cannot
// cycle.
inline constexpr double kClearanceSamples[3] = {0.25, 0.5, 0.75};
inline constexpr double kPruneFraction = 0.5;

class ClearanceSet final : public ConstraintSet {
 public:
  ClearanceSet(const Solid& solid, const Eigen::Ref<const Path>& path,
               double clearance, bool prune = false,
               const std::vector<int>* keep = nullptr);
  std::string name() const override { return "clearance"; }
  std::string metric() const override { return "max_segment_depth"; }
  int num_rows() const override { return static_cast<int>(rows_.size()); }
  int span() const override { return 2; }
  int first_waypoint(int row) const override { return rows_[row] / samples_; }
  double lower(int /*row*/) const override { return -kInfinity; }
  double upper(int /*row*/) const override { return 0.0; }
  RowEval Evaluate(int row, const Vec3* points,
                   bool derivatives) const override;

  // Sampled: per sample, its face or -1 (no row). Exact: per step, 1 or -1.
  std::vector<int> choices() const override;
  // Remakes the faces of the sampled rows (not which samples have one).
  int Update(const Eigen::Ref<const Path>& path) override;
  // The face a sampled row bounds.
  int face(int row) const { return faces_[rows_[row]]; }
  // Rows hold the exact chord depth (a solid of quadric faces).
  bool exact() const { return exact_; }

 private:
  // Per sample (samples_ per step): its face and depth (first-order at the
  // sample, or the exact chord depth).
  void ChooseFaces(const Eigen::Ref<const Path>& path, std::vector<int>* faces,
                   std::vector<double>* depths) const;
  RowEval EvaluateExact(const Vec3* points, bool derivatives) const;
  const Solid* solid_;
  double clearance_;
  bool exact_;
  bool screened_;  // not pruned (Ceres): exact rows stop at the clearance
  int samples_;    // rows a step may have: 1 exact, 3 sampled
  std::vector<int> faces_;  // per sample
  std::vector<int> rows_;   // the samples that have a row
  // Ceres's sampled rows: the last value inside the bound, where and with
  // which face it was taken, and its margin clearance - F / |grad F|.
  struct SampleCache {
    Vec3 at = Vec3::Zero();
    double value = 0.0;
    double margin = 0.0;  // 0: nothing to reuse
    int face = -1;
  };
  mutable std::vector<SampleCache> cache_;  // per row
};

}  // namespace bladepath::constraints
