#include "problems/robot_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>
#include <vector>

#include "problems/metrics.h"
#include "problems/parallel.h"
#include "problems/problem.h"
#include "problems/robot_depth.h"

namespace bladepath {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kGoldenIterations = 40;

// argmax of f on [lo, hi] by golden section; returns the best value seen.
template <typename F>
double GoldenMax(const F& f, double lo, double hi, double* argmax = nullptr,
                 int iterations = kGoldenIterations) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  double best = std::max(f1, f2);
  double best_x = f1 >= f2 ? x1 : x2;
  for (int k = 0; k < iterations; ++k) {
    if (f1 >= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    }
    if (std::max(f1, f2) > best) {
      best = std::max(f1, f2);
      best_x = f1 >= f2 ? x1 : x2;
    }
  }
  if (argmax != nullptr) *argmax = best_x;
  return best;
}

// The root s nearest 0 of F(q + s n) = 0 on `face`; false if none found
// within |s| <= max_s (a Newton iterate beyond it has left the part: a face
// such as the loft's is not defined far from it).
bool NormalRoot(const Face& face, const Vec3& q, const Vec3& n, double max_s,
                double* s) {
  if (const QuadricCoefficients* quad = face.quadric()) {
    // F(q + s n) = c + b s + a s^2 exactly.
    const double a = n.dot(quad->A * n);
    const double b = face.Gradient(q).dot(n);
    const double c = face.Value(q);
    if (std::abs(a) <= 1e-300) {
      if (b == 0.0) return false;
      *s = -c / b;
      return true;
    }
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return false;
    // The cancellation-free pair of roots.
    const double h = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    const double r1 = h / a;
    const double r2 = h != 0.0 ? c / h : r1;
    *s = std::abs(r1) < std::abs(r2) ? r1 : r2;
    return true;
  }
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    const Vec3 x = q + t * n;
    const double d = face.Gradient(x).dot(n);
    if (!(std::abs(d) > 0.0)) return false;
    const double step = face.Value(x) / d;
    t -= step;
    if (!(std::abs(t) <= max_s)) return false;
    if (std::abs(step) <= 1e-14 * (1.0 + std::abs(t))) {
      *s = t;
      return std::isfinite(t);
    }
  }
  return false;
}

// x lies on every face of S but `m` to within `tol` (first-order distance).
bool OnOtherFaces(const Solid& solid, const Vec3& x, int m, double tol) {
  for (int k = 0; k < solid.num_faces(); ++k) {
    if (k != m && SignedDistanceEstimate(solid.face(k), x) < -tol) return false;
  }
  return true;
}

}  // namespace

Vec3 OutwardNormal(const Solid& solid, const Vec3& p) {
  const Vec3 p0 = solid.ProjectOntoBoundary(p);
  const Vec3 g = solid.face(solid.NearestFace(p0)).Gradient(p0);
  const double norm = g.norm();
  if (!(norm > kMinFaceGradient)) return Vec3::Constant(kNaN);
  return -g / norm;  // F > 0 inside: -grad F points out
}

namespace {

// The disc of a foot at p: its centre on the boundary, its face and frame,
// and the footprint's own offset h along n (the foot plane passes through p,
// not p0: a foot that does not touch cannot seal).
struct FootFrame {
  Vec3 p0, n, u, v;
  double h = 0.0;
  int face = -1;
};

bool MakeFootFrame(const Solid& solid, const Vec3& p, FootFrame* f) {
  f->p0 = solid.ProjectOntoBoundary(p);
  f->face = solid.NearestFace(f->p0);
  const Vec3 g = solid.face(f->face).Gradient(f->p0);
  if (!(g.norm() > kMinFaceGradient)) return false;
  f->n = -g.normalized();
  PerpendicularPair(f->n, &f->u, &f->v);
  // |p - p0| whole, so that the centre's deviation is the footprint's
  // distance off the surface even where p0 lies on an edge (p - p0 then not
  // along n); signed by the side along n.
  const Vec3 off = p - f->p0;
  f->h = std::copysign(off.norm(), off.dot(f->n));
  return true;
}

double FrameSample(const Solid& solid, const FootFrame& f, double rho,
                   double theta) {
  const Face& face = solid.face(f.face);
  const double size = solid.bounding_box().Diagonal();
  const double tol = 1e-9 * size;
  const Vec3 q = f.p0 + rho * (std::cos(theta) * f.u + std::sin(theta) * f.v);
  double s = 0.0;
  const bool hit = NormalRoot(face, q, f.n, size, &s);
  // The foot plane's point above q is q + h n; the surface's is q + s n.
  if (hit && OnOtherFaces(solid, q + s * f.n, f.face, tol)) {
    return std::abs(s - f.h);
  }
  // Over an edge or off the face: how far the foot is from the part.
  return std::max(hit ? std::abs(s - f.h) : 0.0,
                  solid.BoundaryDistance(q + f.h * f.n));
}

}  // namespace

double FootSampleDeviation(const Solid& solid, const Vec3& p, double rho,
                           double theta) {
  FootFrame f;
  if (!MakeFootFrame(solid, p, &f)) return kNaN;
  return FrameSample(solid, f, rho, theta);
}

double FootDeviation(const Solid& solid, const Vec3& p, double radius,
                     FootSample* worst_sample, const FootSampling& sampling) {
  FootFrame f;
  if (!MakeFootFrame(solid, p, &f)) return kNaN;
  const auto sample = [&](double rho, double theta) {
    return FrameSample(solid, f, rho, theta);
  };
  FootSample arg;
  double worst = -1.0, worst_rim = -1.0;
  int worst_k = 0;
  const double dtheta = 2.0 * M_PI / sampling.rim_angles;
  for (int k = 0; k < sampling.rim_angles; ++k) {
    for (int ring = 1; ring <= sampling.rings; ++ring) {
      const double d = sample(ring * radius / (sampling.rings + 1), k * dtheta);
      if (d > worst) {
        worst = d;
        arg = {ring * radius / (sampling.rings + 1), k * dtheta};
      }
    }
    const double d = sample(radius, k * dtheta);
    if (d > worst_rim) {
      worst_rim = d;
      worst_k = k;
    }
  }
  if (worst_rim >= worst) {
    worst = worst_rim;
    arg = {radius, worst_k * dtheta};
  }
  double best_theta = arg.theta;
  const double refined =
      GoldenMax([&](double theta) { return sample(radius, theta); },
                (worst_k - 1) * dtheta, (worst_k + 1) * dtheta, &best_theta,
                sampling.golden_iterations);
  if (refined > worst) {
    worst = refined;
    arg = {radius, best_theta};
  }
  // The centre: the footprint's own distance off the surface, the maximum
  // where the surface curves towards the foot (concave) less than that.
  const double centre = sample(0.0, 0.0);
  if (centre > worst) {
    worst = centre;
    arg = {0.0, 0.0};
  }
  if (worst_sample != nullptr) *worst_sample = arg;
  return std::max(worst, 0.0);
}

double SegmentDepth(const Solid& solid, const Vec3& a, const Vec3& b,
                    double stop_below) {
  if (AllQuadricFaces(solid)) {
    return QuadricChordDepth(solid, a, b, stop_below).depth;
  }
  return BoundedChordDepth(solid, a, b, stop_below).depth;
}

RobotMetrics ComputeRobotMetrics(const Solid& solid, const Robot& robot,
                                 const Eigen::Ref<const Path>& path,
                                 int workers) {
  RobotMetrics m;
  m.steps = static_cast<int>(path.rows()) - 1;
  if (!path.allFinite() || path.rows() < 2) {
    m.max_step = m.min_step = m.min_foot_margin = m.max_segment_depth = kNaN;
    return m;
  }
  const int rows = static_cast<int>(path.rows());
  const auto point = [&](int i) -> Vec3 { return path.row(i).transpose(); };
  // A loft's chord bound converges slowly where the chord runs shallow
  // (robot_depth.h); only the largest counts, so each chord is refined only
  // until its bound is below the largest so far. The quadric one is cheap and
  // kept exact per chord. The workers take every workers-th footprint and
  // chord, each chord refined below its worker's own largest; the serial
  // pass below then reads off each chord's depth at the largest before it in
  // path order (ChordStops), so the numbers do not depend on the threads.
  const bool quadric = AllQuadricFaces(solid);
  std::vector<double> deviation(rows), depth(rows - 1);
  std::vector<ChordStops> stops(quadric ? 0 : rows - 1);
  if (workers <= 0) workers = WorkersFor(rows);
  RunWorkers(workers, [&](int w, int n) {
    for (int i = w; i < rows; i += n) {
      deviation[i] = FootDeviation(solid, point(i), robot.foot_radius);
    }
    double largest = 0.0;
    for (int i = w; i + 1 < rows; i += n) {
      depth[i] =
          quadric ? QuadricChordDepth(solid, point(i), point(i + 1)).depth
                  : BoundedChordDepth(solid, point(i), point(i + 1), largest,
                                      kBoundedChordDepthMaxSamples, &stops[i])
                        .depth;
      largest = std::max(largest, depth[i]);
    }
  });
  m.min_step = std::numeric_limits<double>::infinity();
  double worst_deviation = 0.0;
  for (int i = 0; i < rows; ++i) {
    const double dev = deviation[i];
    if (i == 0) m.start_foot_margin = robot.foot_tolerance - dev;
    if (i + 1 == rows) m.goal_foot_margin = robot.foot_tolerance - dev;
    worst_deviation = std::isnan(dev) ? dev : std::max(worst_deviation, dev);
    if (std::isnan(worst_deviation)) break;
  }
  m.min_foot_margin = robot.foot_tolerance - worst_deviation;
  if (std::isnan(worst_deviation)) {
    m.start_foot_margin = m.goal_foot_margin = kNaN;
  }
  for (int i = 0; i + 1 < rows; ++i) {
    const double step = (point(i + 1) - point(i)).norm();
    m.max_step = std::max(m.max_step, step);
    m.min_step = std::min(m.min_step, step);
    double d = depth[i];
    if (!quadric && !stops[i].DepthAt(m.max_segment_depth, &d)) {
      d = BoundedChordDepth(solid, point(i), point(i + 1), m.max_segment_depth)
              .depth;
    }
    m.max_segment_depth = std::max(m.max_segment_depth, d);
  }
  return m;
}

std::string RobotViolation(const Robot& robot, const RobotMetrics& m) {
  char buf[160];
  // Written as !(ok) so that NaN breaks the limit.
  for (const auto& [end, margin] : {std::pair{"start", m.start_foot_margin},
                                    std::pair{"goal", m.goal_foot_margin}}) {
    if (margin < -kFeasibilityTolerance) {
      std::snprintf(buf, sizeof buf,
                    "problem infeasible: the %s is a forbidden footprint "
                    "(foot margin %.6g m < 0, foot_tolerance %g m)",
                    end, margin, robot.foot_tolerance);
      return buf;
    }
  }
  if (!(m.max_step <= robot.step_max * (1.0 + kStepTolerance))) {
    std::snprintf(buf, sizeof buf, "max_step %.6g m > step_max %g m",
                  m.max_step, robot.step_max);
    return buf;
  }
  if (robot.step_min &&
      !(m.min_step >= *robot.step_min * (1.0 - kStepTolerance))) {
    std::snprintf(buf, sizeof buf, "min_step %.6g m < step_min %g m",
                  m.min_step, *robot.step_min);
    return buf;
  }
  if (!(m.min_foot_margin >= -kFeasibilityTolerance)) {
    std::snprintf(buf, sizeof buf,
                  "min_foot_margin %.6g m < 0 (foot_tolerance %g m)",
                  m.min_foot_margin, robot.foot_tolerance);
    return buf;
  }
  if (robot.clearance &&
      !(m.max_segment_depth <= *robot.clearance + kFeasibilityTolerance)) {
    std::snprintf(buf, sizeof buf, "max_segment_depth %.6g m > clearance %g m",
                  m.max_segment_depth, *robot.clearance);
    return buf;
  }
  return "";
}

}  // namespace bladepath
