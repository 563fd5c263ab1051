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
inline constexpr double kClearanceSamples[3] = {0.25, 0.5, 0.75};

class ClearanceSet final : public ConstraintSet {
 public:
  ClearanceSet(const Solid& solid, const Eigen::Ref<const Path>& path,
               double clearance);
  std::string name() const override { return "clearance"; }
  std::string metric() const override { return "max_segment_depth"; }
  int num_rows() const override { return static_cast<int>(faces_.size()); }
  int span() const override { return 2; }
  int first_waypoint(int row) const override { return row / kSamples; }
  double lower(int /*row*/) const override { return -kInfinity; }
  double upper(int /*row*/) const override { return 0.0; }
  RowEval Evaluate(int row, const Vec3* points,
                   bool derivatives) const override;

  std::vector<int> choices() const override { return faces_; }
  int Update(const Eigen::Ref<const Path>& path) override;
  // The face row `row` bounds.
  int face(int row) const { return faces_[row]; }

 private:
  static constexpr int kSamples = 3;
  std::vector<int> ChooseFaces(const Eigen::Ref<const Path>& path) const;
  const Solid* solid_;
  double clearance_;
  std::vector<int> faces_;  // kSamples rows per step
};

}  // namespace bladepath::constraints
