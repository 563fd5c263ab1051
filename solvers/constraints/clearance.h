#pragma once

#include <vector>

#include "problems/solid.h"
#include "solvers/constraints/constraint_set.h"

namespace bladepath::constraints {

// The robot's clearance, sampled: for each step i and each sample
// t in kClearanceSamples, the point q = (1 - t) P_i + t P_{i+1} of the chord
// must lie at most `clearance` deep inside face a, the face of smallest
// F / |grad F| at q on the path the set is built from (depth in a solid is
// the smallest face depth; outside, the face q is most outside of):
//   g = F_a(q) - clearance |grad F_a(q)| <= 0,
// i.e. F_a / |grad F_a| <= clearance, the first-order distance to face a.
// On a convex face F / |grad F| is at least the true depth (a cylinder's:
// (R^2 - r^2) / 2r >= R - r), so the row is conservative there. The Hessian
// is exact for quadrics (constant Hessian); other faces' third derivatives
// are left out. Judged by max_segment_depth, which samples every chord
// densely; the rows only hold three points of it.
// With `prune`, a sample whose first-order depth at the path is below
// kPruneFraction x clearance gets no row (most chords on a blade lie a few
// mm deep); choices() marks it -1, so a solver that rebuilds the set (Ipopt's
// outer loop) goes on while a pruned sample comes near its bound. A sample
// with a row in `keep` (a previous build's choices()) keeps it, so that the
// rows only grow and the rebuilding cannot cycle.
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
  int first_waypoint(int row) const override { return rows_[row] / kSamples; }
  double lower(int /*row*/) const override { return -kInfinity; }
  double upper(int /*row*/) const override { return 0.0; }
  RowEval Evaluate(int row, const Vec3* points,
                   bool derivatives) const override;

  std::vector<int> choices() const override;
  // Remakes the faces of the rows (not which samples have one).
  int Update(const Eigen::Ref<const Path>& path) override;
  // The face row `row` bounds.
  int face(int row) const { return faces_[rows_[row]]; }

 private:
  static constexpr int kSamples = 3;
  // Per sample (kSamples per step): its face and first-order depth there.
  void ChooseFaces(const Eigen::Ref<const Path>& path, std::vector<int>* faces,
                   std::vector<double>* depths) const;
  const Solid* solid_;
  double clearance_;
  std::vector<int> faces_;  // per sample
  std::vector<int> rows_;   // the samples that have a row
};

}  // namespace bladepath::constraints
