#pragma once

#include <cmath>
#include <vector>

#include "problems/robot_metrics.h"
#include "problems/solid.h"
#include "solvers/constraints/constraint_set.h"

namespace bladepath::constraints {

// The robot's feet: one row per free footprint i (1..N-2; the fixed start and
// goal are the problem's, judged by RobotViolation),
//   g = FootDeviation(solid, P_i, foot_radius) <= foot_tolerance,
// the function min_foot_margin takes the worst of, sampled at the centre and
// on the rim only (16 angles and golden section; the metric adds 48 angles and
// three inner rings: 1.06 ms against 0.24 ms a footprint on the lofted blade):
// on a face the surface's height over the disc is, to second order, a
// quadratic form, and its distance from the foot plane largest on the rim or,
// off a concave face, at the centre, where both find the same maximum (the
// tests compare them), so a path that keeps the rows keeps the metric; where
// the disc overhangs an edge the metric's extra samples may find more, and the
// metric judges. FootDeviation is a maximum over samples of the foot's disc;
// its gradient is, after Danskin's theorem, the gradient of the sample that
// attains it (FootSample), which is taken by central differences of that one
// sample (h = 1e-7 m; the sample is the exact root of a quadratic on quadric
// faces, Newton on the blade, so no closed form is worth its frame
// derivatives). The Hessian is left zero: a Gauss-Newton row, the solver's own
// linearisation of g each iteration. Even so a row is costly on the lofted
// blade (exact samples, Newton on the loft), so a cheap screen stands in for it
// well inside the bound: kappa_max r^2 / 2 at the nearest boundary point (the
// sagitta to first order; not a bound), or infinity where another face is
// within 2 r of it (the disc may overhang an edge). With `prune` (Ipopt, which
// rebuilds the set until choices() settle), a footprint whose screen is below
// kFootPruneFraction x foot_tolerance gets no row; choices() marks it -1 and
// a row in `keep` (a previous build's choices()) is kept, as ClearanceSet.
// Without (Ceres, which keeps its rows), every free footprint has a row and
// Evaluate returns the screen with a zero gradient where it is below that
// fraction: a penalty residual is zero inside the bound whatever the value.
// Each row's screen is cached and reused while its footprint stays within
// 0.1 foot_radius of where it was taken (the curvature barely changes over
// 5 mm of a blade; a projection there costs ~10 us, every Ceres evaluation).
// Above the screen's fraction, an exact value below foot_tolerance is kept
// with its footprint and returned (zero gradient) while the footprint has
// moved less than half its margin foot_tolerance - value: a rim sample's
// deviation moves with the footprint at most about as fast (slope 1: the
// distance off the part where the disc overhangs an edge, less on a face),
// so the row stays inside its bound, where its penalty is zero. Inside the
// bound the gradient (central differences) is not taken either.
// Either way the metric, not the screen, judges the result.
// FootDeviation counts the footprint's own distance h off the surface (the
// foot plane passes through the footprint), so the row keeps a foot on the
// blade. With `offsets` (feasibility `outside`, where a footprint may leave
// its face) the screen adds h, taken afresh at every evaluation (the cached
// part is the shape's), and an exact value is reused within a quarter of its
// margin (h moves as fast as the footprint, the rim sample about as fast
// again). Without (`on_surface`: the face rows hold h at 0) the screen is the
// shape's alone.
inline constexpr double kFootPruneFraction = 0.5;

class FootSet final : public ConstraintSet {
 public:
  FootSet(const Solid& solid, const Eigen::Ref<const Path>& path,
          double foot_radius, double foot_tolerance, bool prune = false,
          const std::vector<int>* keep = nullptr, bool offsets = true);
  std::string name() const override { return "foot"; }
  std::string metric() const override { return "min_foot_margin"; }
  int num_rows() const override { return static_cast<int>(rows_.size()); }
  int span() const override { return 1; }
  int first_waypoint(int row) const override { return rows_[row]; }
  double lower(int /*row*/) const override { return -kInfinity; }
  double upper(int /*row*/) const override { return foot_tolerance_; }
  RowEval Evaluate(int row, const Vec3* points,
                   bool derivatives) const override;
  bool has_hessian() const override { return false; }
  // Per waypoint 0..N-1: 1 where a row holds it, else -1.
  std::vector<int> choices() const override;
  // The first-order estimate of FootDeviation at p, or kInfinity (above).
  double Screen(const Vec3& p) const;

 private:
  // Screen's part from the surface's shape; *p0 gets p's boundary point.
  double ShapeScreen(const Vec3& p, Vec3* p0) const;
  // The footprint's distance off the surface where `offsets_`, else 0.
  double Offset(const Vec3& p) const;

  const Solid* solid_;
  double foot_radius_;
  double foot_tolerance_;
  int num_waypoints_;
  bool screened_;  // Evaluate uses Screen below the fraction
  bool offsets_;   // the screen counts the footprint's offset
  struct ScreenCache {
    Vec3 at;
    double value;  // ShapeScreen at `at`
    // The last exact value below foot_tolerance (NaN: none), taken at
    // last_[row].at and reused while the footprint moves less than half the
    // margin foot_tolerance - exact.
    double exact;
  };
  mutable std::vector<ScreenCache> cache_;  // per row, when screened_
  // Per row, the last exact FootDeviation and where it was taken: Ipopt
  // asks for a row's Jacobian at the point whose value it just took, and
  // Ceres for the residual's Jacobian where it just took the cost.
  struct LastExact {
    Vec3 at = Vec3::Constant(std::nan(""));
    double value = 0.0;
    FootSample sample;
  };
  mutable std::vector<LastExact> last_;
  std::vector<int> rows_;  // the waypoints that have a row
};

}  // namespace bladepath::constraints
