#include "solvers/search/way_round.h"

#include <cmath>

namespace bladepath::search {

namespace {

constexpr int kMaxDepth = 6;  // cells down to 1/64 of the ball's radius

struct HalfBall {
  Vec3 centre;
  double radius;
  Vec3 away;  // unit, perpendicular to the chord: the other side
};

// Whether the cube about `p` with half-side `h` may hold a feasible point
// of the half-ball.
bool MayHoldFeasible(const Solid& solid, const HalfBall& b, const Vec3& p,
                     double h, int depth) {
  const double half_diagonal = std::sqrt(3.0) * h;
  const Vec3 d = p - b.centre;
  if (d.norm() > b.radius + half_diagonal) return false;
  if (d.dot(b.away) < -half_diagonal) return false;
  const bool in_region = d.norm() <= b.radius && d.dot(b.away) >= 0.0;
  if (in_region && !solid.Inside(p)) return true;
  if (solid.Penetration(p) > half_diagonal) return false;
  if (depth == kMaxDepth) return true;
  for (int k = 0; k < 8; ++k) {
    const Vec3 q = p + 0.5 * h *
                           Vec3((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0,
                                (k & 4) ? 1.0 : -1.0);
    if (MayHoldFeasible(solid, b, q, 0.5 * h, depth + 1)) return true;
  }
  return false;
}

}  // namespace

bool OtherSideWithin(const Problem& problem, const Eigen::Ref<const Path>& path,
                     double bound) {
  const int n = static_cast<int>(path.rows()) - 1;  // segments
  if (n < 2) return true;
  const int m = n / 2;
  const Vec3 chord = problem.goal - problem.start;
  const Vec3 centre = problem.start + (static_cast<double>(m) / n) * chord;
  const double excess = bound - chord.squaredNorm() / n;
  if (!(excess > 0.0)) return true;
  const double radius = std::sqrt(excess * m * (n - m) / n);
  // The side the path passes on, seen across the chord.
  const Vec3 axis = chord.normalized();
  Vec3 side = path.row(m).transpose() - centre;
  side -= side.dot(axis) * axis;
  if (!(side.norm() > 1e-6 * problem.Size())) return true;
  const HalfBall ball{centre, radius, Vec3(-side.normalized())};
  return MayHoldFeasible(*problem.solid, ball, centre, radius, 0);
}

}  // namespace bladepath::search
