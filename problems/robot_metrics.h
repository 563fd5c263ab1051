#pragma once

#include <limits>
#include <string>

#include "problems/robot.h"
#include "problems/solid.h"

namespace bladepath {

// Step lengths are judged to this relative tolerance: max_step may exceed
// step_max, and min_step fall below step_min, by that fraction of the limit.
// Foot margins and segment depths are lengths off or into the surface and
// share kFeasibilityTolerance (metrics.h) with the face constraint.
inline constexpr double kStepTolerance = 1e-9;

// The robot's judge of a path, from its waypoints (the footprints) alone.
struct RobotMetrics {
  int steps = 0;          // N - 1 segments between consecutive footprints
  double max_step = 0.0;  // largest |P_{i+1} - P_i|
  double min_step = 0.0;  // smallest |P_{i+1} - P_i|
  // foot_tolerance - worst FootDeviation (which counts the footprint's
  // distance off the surface)
  double min_foot_margin = 0.0;
  // foot_tolerance - FootDeviation at the fixed start and goal: where either
  // is negative no path exists.
  double start_foot_margin = 0.0;
  double goal_foot_margin = 0.0;
  double max_segment_depth = 0.0;  // worst SegmentDepth
};

// How far the boundary of S leaves the plane of a foot of radius r placed at
// the footprint p: p0 is p projected onto the boundary, n the outward normal
// of the nearest face there, and the foot plane passes through p with normal
// n, h = |p - p0| off the surface (signed by the side along n; 0 on the
// surface). A sample of the disc at w (w ⟂ n, |w| <= r) is |s - h|, s the
// distance along n from p0 + w to that face's surface, so the centre's is the
// footprint's own distance off the surface and a footprint that floats off
// by h deviates by at least h: a vacuum foot that does not touch cannot seal.
// Each sample is exact (the root of a quadratic for quadric faces, Newton on
// F otherwise); the disc is sampled at its centre, at 64 angles on its rim
// and on three inner rings, and the worst rim angle refined by golden
// section, so the maximum is an estimate from below, exact where it lies on
// a sampled direction (a cylinder's: along the curvature direction). On the
// surface (h = 0) it is to first order kappa_max r^2 / 2; h off a convex
// face, h more. Where the surface point found is not on S (the disc
// overhangs an edge of the part) or the normal line misses the face, the
// plane point's distance to S's boundary counts instead, if larger.
// `worst_sample`, if given, receives the disc sample the maximum was found at
// (what FootSet differentiates, after Danskin's theorem).
struct FootSample {
  double rho = 0.0;    // m from the disc's centre
  double theta = 0.0;  // rad, in PerpendicularPair's frame of the normal
};
// `sampling`: the metric's is the default; FootSet takes a coarser one.
struct FootSampling {
  int rim_angles = 64;  // the worst is refined by golden section
  int rings = 3;        // inner rings at radius k r / (rings + 1)
  // Golden-section steps on the worst rim bracket: 40 leave it 1e-8 of its
  // width; 20 leave 7e-5, a deviation off by its second order, ~1e-9 of it.
  int golden_iterations = 40;
};
double FootDeviation(const Solid& solid, const Vec3& p, double radius,
                     FootSample* worst_sample = nullptr,
                     const FootSampling& sampling = {});

// One sample of FootDeviation's disc at p: the deviation at (rho, theta).
double FootSampleDeviation(const Solid& solid, const Vec3& p, double rho,
                           double theta);

// The outward unit normal at the boundary point nearest p, from the
// gradient of the nearest face there.
Vec3 OutwardNormal(const Solid& solid, const Vec3& p);

// An upper bound on the largest Solid::Penetration along the segment
// [a, b] (robot_depth.h): on a solid of quadric faces QuadricChordDepth's,
// within kChordDepthTolerance (1e-13 m) of the maximum; otherwise (a lofted
// blade) BoundedChordDepth's, within kBoundedChordDepthTolerance (1e-6 m).
// With `stop_below` it may stop at any bound at most that.
double SegmentDepth(
    const Solid& solid, const Vec3& a, const Vec3& b,
    double stop_below = -std::numeric_limits<double>::infinity());

// On `workers` threads (0: WorkerThreads(), parallel.h); the numbers are
// the same bits for any count.
RobotMetrics ComputeRobotMetrics(const Solid& solid, const Robot& robot,
                                 const Eigen::Ref<const Path>& path,
                                 int workers = 0);

// Empty when the metrics keep the robot's limits, else the first broken
// one, e.g. "max_step 0.3 m > step_max 0.2 m". A forbidden start or goal
// footprint comes first: it makes the problem itself infeasible.
std::string RobotViolation(const Robot& robot, const RobotMetrics& m);

}  // namespace bladepath
