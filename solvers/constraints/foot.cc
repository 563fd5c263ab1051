#include "solvers/constraints/foot.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "problems/face.h"
#include "problems/parallel.h"
#include "problems/problem.h"
#include "problems/robot_metrics.h"

namespace bladepath::constraints {

namespace {
constexpr double kDifferenceStep = 1e-7;  // m
// The rim at 16 angles, the worst refined by golden section as the metric's
// 64: a quadratic form's maximum over the disc lies on the rim, at one of
// two opposite angles each a quarter turn wide, which both find alike.
// Twenty golden-section steps instead of the metric's 40: the bracket ends
// 7e-5 of its width wide, the maximum off by ~1e-9 of itself.
constexpr FootSampling kSetSampling = {16, 0, 20};
// A screen is reused while its footprint stays within this many foot radii:
// the edge test's 2 r leaves r of room, so the disc stays off an edge the
// screen did not see, and a blade's curvature barely changes over 25 mm.
constexpr double kScreenReuse = 0.5;
// An exact value inside the bound is reused within this fraction of its
// margin (foot.h): on the surface a rim sample moves at most about as fast
// as the footprint; off it the offset moves as fast again.
constexpr double kExactReuse = 0.5;
constexpr double kExactReuseOffsets = 0.25;
}  // namespace

FootSet::FootSet(const Solid& solid, const Eigen::Ref<const Path>& path,
                 double foot_radius, double foot_tolerance, bool prune,
                 const std::vector<int>* keep, bool offsets)
    : solid_(&solid),
      foot_radius_(foot_radius),
      foot_tolerance_(foot_tolerance),
      num_waypoints_(static_cast<int>(path.rows())),
      screened_(!prune),
      offsets_(offsets) {
  const bool kept =
      keep != nullptr && static_cast<int>(keep->size()) == num_waypoints_;
  // Each footprint's screen is its own (the faces' caches are per thread),
  // so the workers give the same rows as one thread.
  std::vector<char> row(std::max(num_waypoints_, 0), 0);
  const int free = std::max(num_waypoints_ - 2, 0);
  RunPooled(WorkersFor(free), [&](int w, int n) {
    for (int i = 1 + w; i + 1 < num_waypoints_; i += n) {
      row[i] = !prune || (kept && (*keep)[i] >= 0) ||
               !(Screen(path.row(i).transpose()) <
                 kFootPruneFraction * foot_tolerance);
    }
  });
  for (int i = 1; i + 1 < num_waypoints_; ++i) {
    if (row[i]) rows_.push_back(i);
  }
  last_.assign(rows_.size(), LastExact{});
  if (screened_) {
    cache_.assign(rows_.size(), {Vec3::Zero(), std::nan(""), std::nan("")});
  }
}

double FootSet::Screen(const Vec3& p) const {
  Vec3 p0;
  const double shape = ShapeScreen(p, &p0);
  return offsets_ ? shape + (p - p0).norm() : shape;
}

double FootSet::Offset(const Vec3& p) const {
  return offsets_ ? solid_->BoundaryDistance(p) : 0.0;
}

double FootSet::ShapeScreen(const Vec3& p, Vec3* p0_out) const {
  const Vec3 p0 = solid_->ProjectOntoBoundary(p);
  *p0_out = p0;
  // p0 lies on its nearest face m0, where |F| / |grad F| is ~0: the face of
  // the smallest is m0, or another within 2 r of p0, which makes the screen
  // infinite all the same, so Solid::NearestFace (a projection onto every
  // face) is not needed.
  int m = 0, close = 0;
  double best = kInfinity;
  for (int k = 0; k < solid_->num_faces(); ++k) {
    const double d = std::abs(SignedDistanceEstimate(solid_->face(k), p0));
    close += d < 2.0 * foot_radius_;
    if (d < best) {
      best = d;
      m = k;
    }
  }
  if (close > 1) return kInfinity;  // the disc may reach an edge
  const Face& face = solid_->face(m);
  const Eigen::Vector2d kappa = PrincipalCurvatures(face, p0);
  const double k = kappa.cwiseAbs().maxCoeff();
  if (!std::isfinite(k)) return kInfinity;
  double screen = 0.5 * k * foot_radius_ * foot_radius_;
  // The curvature at p0 does not see a disc that overhangs a sharp turn of
  // the same face (a blunt trailing edge of the loft, flat across its
  // thickness): the rim's first-order distance off the face does, and on a
  // smooth patch it is about the normal curvature's sagitta, below the above.
  const Vec3 grad = face.Gradient(p0);
  if (!(grad.norm() > 0.0)) return kInfinity;
  Vec3 u, v;
  PerpendicularPair(grad.normalized(), &u, &v);
  for (const Vec3& w : {u, v, Vec3(-u), Vec3(-v)}) {
    const double d =
        std::abs(SignedDistanceEstimate(face, p0 + foot_radius_ * w));
    if (!std::isfinite(d)) return kInfinity;
    screen = std::max(screen, d);
  }
  return screen;
}

std::vector<int> FootSet::choices() const {
  std::vector<int> out(num_waypoints_, -1);
  for (int i : rows_) out[i] = 1;
  return out;
}

RowEval FootSet::Evaluate(int row, const Vec3* points, bool derivatives) const {
  RowEval e;
  if (screened_) {
    // One row is evaluated by one thread at a time (a residual block).
    ScreenCache& c = cache_[row];
    double screen = 0.0;
    if (!(std::isfinite(c.value) &&
          (points[0] - c.at).norm() < kScreenReuse * foot_radius_)) {
      Vec3 p0;
      c = {points[0], ShapeScreen(points[0], &p0), std::nan("")};
      screen = c.value + (offsets_ ? (points[0] - p0).norm() : 0.0);
    } else {
      screen = c.value + Offset(points[0]);
    }
    if (screen < kFootPruneFraction * foot_tolerance_) {
      e.value = screen;  // well inside the bound: no gradient needed
      return e;
    }
    // An exact value inside the bound stands while the footprint has moved
    // less than half its margin (a sample's deviation changes at most as
    // fast as the footprint moves): the residual is zero either way.
    if (std::isfinite(c.exact) &&
        (points[0] - last_[row].at).norm() <
            (offsets_ ? kExactReuseOffsets : kExactReuse) *
                (foot_tolerance_ - c.exact)) {
      e.value = c.exact;
      return e;
    }
  }
  LastExact& last = last_[row];
  // Bitwise: -0 and +0 are equal as numbers but need not give equal bits.
  if (std::memcmp(last.at.data(), points[0].data(), sizeof(Vec3)) != 0) {
    last.value = FootDeviation(*solid_, points[0], foot_radius_, &last.sample,
                               kSetSampling);
    last.at = points[0];
  }
  const FootSample& at = last.sample;
  e.value = last.value;
  if (screened_) {
    ScreenCache& c = cache_[row];
    c.exact = e.value < foot_tolerance_ ? e.value : std::nan("");
    // Inside the bound a penalty residual is zero, its gradient unused.
    if (e.value <= foot_tolerance_) return e;
  }
  if (!derivatives) return e;
  for (int k = 0; k < 3; ++k) {
    Vec3 plus = points[0], minus = points[0];
    plus[k] += kDifferenceStep;
    minus[k] -= kDifferenceStep;
    e.gradient[k] = (FootSampleDeviation(*solid_, plus, at.rho, at.theta) -
                     FootSampleDeviation(*solid_, minus, at.rho, at.theta)) /
                    (2.0 * kDifferenceStep);
  }
  return e;
}

}  // namespace bladepath::constraints
