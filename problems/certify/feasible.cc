#include "problems/certify/feasible.h"

#include <algorithm>

#include "problems/certify/branch_bound.h"
#include "problems/metrics.h"

namespace bladepath::certify {
namespace {

constexpr double kFeasibleTol = 1e-9;

}  // namespace

// Outside: no free waypoint inside (exact test); on_surface: also within
// 1e-9 m of the boundary. Cheaper than ComputeMetrics, whose distance of a
// point far outside searches edges and vertices.
bool IsFeasible(const Problem& problem, const Path& path) {
  const Solid& solid = *problem.solid;
  for (Eigen::Index i = 1; i + 1 < path.rows(); ++i) {
    const Vec3 p = path.row(i).transpose();
    if (!p.allFinite()) return false;
    if (problem.feasibility == Feasibility::kOutside) {
      if (solid.Inside(p)) return false;
    } else if (!(solid.BoundaryDistance(p) <= kFeasibleTol)) {
      return false;
    }
  }
  return true;
}

// How far waypoint p is from satisfying the problem's constraint: the
// depth inside, or (on_surface, outside) the largest first-order distance
// to a face it is beyond; only used to choose where to branch.
double Violation(const Problem& problem, const Vec3& p) {
  const Solid& solid = *problem.solid;
  if (solid.Inside(p)) return solid.Penetration(p);
  if (problem.feasibility == Feasibility::kOutside) return 0.0;
  double beyond = 0.0;
  for (int m = 0; m < solid.num_faces(); ++m) {
    beyond = std::max(beyond, -SignedDistanceEstimate(solid.face(m), p));
  }
  return beyond;
}

namespace {

// A waypoint just outside the solid (within 1e-6 of the part's size of
// the face it is outside of) moved onto that face: a relaxed minimiser's
// waypoints sit a round-off of the multipliers off their faces, which
// costs energy to first order.
Vec3 SnapOntoFace(const Solid& solid, const Vec3& x, double size) {
  int best = -1;
  double best_d = 1e-6 * size;
  for (int m = 0; m < solid.num_faces(); ++m) {
    const double d = -SignedDistanceEstimate(solid.face(m), x);
    if (d >= 0.0 && d <= best_d) {
      best_d = d;
      best = m;
    }
  }
  Vec3 q;
  if (best < 0 || !solid.face(best).NearestSurfacePoint(x, &q)) return x;
  return solid.ProjectOutside(q);
}

}  // namespace

bool MakeFeasible(const Problem& problem, const Path& path, Path* feasible,
                  double* energy) {
  if (path.rows() != problem.num_waypoints || !path.allFinite()) return false;
  const Solid& solid = *problem.solid;
  const bool outside = problem.feasibility == Feasibility::kOutside;
  // Outside: inside points pushed out, and (second candidate) points just
  // outside snapped onto their face; on_surface: onto the boundary.
  bool found = false;
  for (const bool snap : {false, true}) {
    if (snap && !outside) break;
    Path p = path;
    for (Eigen::Index i = 1; i + 1 < p.rows(); ++i) {
      const Vec3 x = p.row(i).transpose();
      Vec3 y = outside ? solid.ProjectOutside(x) : solid.ProjectOntoBoundary(x);
      if (snap && y == x) y = SnapOntoFace(solid, x, problem.Size());
      p.row(i) = y.transpose();
    }
    if (!IsFeasible(problem, p)) continue;
    const double e = PathEnergy(p);
    if (!found || e < *energy) {
      *feasible = p;
      *energy = e;
      found = true;
    }
  }
  return found;
}

}  // namespace bladepath::certify
