#include "solvers/search/way_round.h"

#include <algorithm>
#include <cmath>

#include "solvers/search/moves.h"

namespace bladepath::search {

namespace {

constexpr int kMaxDepth = 6;  // cells down to 1/64 of the ball's radius

// The lower bound on the energy of a path whose middle waypoint lies in a
// cell, and the side of the chord that counts as the other side.
struct MiddleBound {
  const Solid* solid;
  Vec3 start, goal;
  int m, n;      // the middle waypoint's index, the segments
  Vec3 centre;   // the chord's point at index m
  Vec3 away;     // unit, perpendicular to the chord: the other side
  double bound;  // the incumbent's energy

  // A k-segment sub-path from x to y has energy >= |y - x|^2 / k, and its
  // waypoint at j = k / 2 lies outside the solid: the least of that sum
  // over points outside is the straight bound plus (1/j + 1/(k - j)) d^2,
  // d the depth of the straight line's point w = x + (j/k)(y - x). Over a
  // cell about y of half-diagonal h, |y - x| and w move by at most h and
  // (j/k) h, and the depth is 1-Lipschitz.
  double SubPath(const Vec3& x, const Vec3& y, int k, double h,
                 bool deep) const {
    const double length = std::max(0.0, (y - x).norm() - h);
    double e = length * length / k;
    const int j = k / 2;
    if (deep && j >= 1 && k - j >= 1) {
      const Vec3 w = x + (static_cast<double>(j) / k) * (y - x);
      const double depth =
          std::max(0.0, solid->Penetration(w) - static_cast<double>(j) / k * h);
      e += (1.0 / j + 1.0 / (k - j)) * depth * depth;
    }
    return e;
  }
  // A lower bound on the energy of every path whose middle waypoint lies
  // in the cube about p with half-diagonal h; without the depth terms (the
  // straight bound, which needs no nearest-point solve) if not `deep`.
  double Energy(const Vec3& p, double h, bool deep = true) const {
    return SubPath(start, p, m, h, deep) + SubPath(goal, p, n - m, h, deep);
  }
};

// Whether the cube about `p` with half-side `h` may hold a feasible middle
// waypoint, on the other side, of a path within the bound.
bool MayHoldFeasible(const MiddleBound& b, const Vec3& p, double h, int depth) {
  const double half_diagonal = std::sqrt(3.0) * h;
  const Vec3 d = p - b.centre;
  if (d.dot(b.away) < -half_diagonal) return false;
  if (b.Energy(p, half_diagonal, false) > b.bound) return false;
  // Zero outside the solid (Solid::Penetration), so no Inside test.
  const double depth_here = b.solid->Penetration(p);
  if (depth_here > half_diagonal) return false;
  if (b.Energy(p, half_diagonal) > b.bound) return false;
  if (d.dot(b.away) >= 0.0 && depth_here == 0.0 &&
      b.Energy(p, 0.0) <= b.bound) {
    return true;
  }
  if (depth == kMaxDepth) return true;
  for (int k = 0; k < 8; ++k) {
    const Vec3 q = p + 0.5 * h *
                           Vec3((k & 1) ? 1.0 : -1.0, (k & 2) ? 1.0 : -1.0,
                                (k & 4) ? 1.0 : -1.0);
    if (MayHoldFeasible(b, q, 0.5 * h, depth + 1)) return true;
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
  // The straight bound alone confines the middle waypoint to this ball.
  const double radius = std::sqrt(excess * m * (n - m) / n);
  // The side the path passes on, seen across the chord.
  const Vec3 axis = chord.normalized();
  Vec3 side = path.row(m).transpose() - centre;
  side -= side.dot(axis) * axis;
  if (!(side.norm() > 1e-6 * problem.Size())) return true;
  const MiddleBound b{
      problem.solid.get(),      problem.start, problem.goal, m, n, centre,
      Vec3(-side.normalized()), bound};
  return MayHoldFeasible(b, centre, radius, 0);
}

bool ChordCutsDeep(const Problem& problem) {
  const Vec3 chord = problem.goal - problem.start;
  for (const double t : {0.25, 0.5, 0.75}) {
    const Vec3 x = problem.start + t * chord;
    if (problem.solid->Penetration(x) > kChordDepthRatio * chord.norm()) {
      return true;
    }
  }
  return false;
}

bool WayRoundSettled(const Problem& problem,
                     const Eigen::Ref<const Path>& on_boundary, double energy) {
  return ChordCutsDeep(problem) && CutSegments(problem, on_boundary).empty() &&
         !OtherSideWithin(problem, on_boundary, energy);
}

}  // namespace bladepath::search
