#include "solvers/search/starts.h"

#include <cmath>
#include <string>

#include "solvers/search/resample.h"

namespace bladepath::search {

void ProjectOntoNearestFaces(const Problem& problem, Path* path) {
  const Solid& solid = *problem.solid;
  for (int i = 1; i + 1 < path->rows(); ++i) {
    const Vec3 p = path->row(i).transpose();
    if (problem.feasibility == Feasibility::kOutside && !solid.Inside(p)) {
      continue;
    }
    Vec3 q;
    if (solid.face(solid.NearestFace(p)).NearestSurfacePoint(p, &q)) {
      path->row(i) = q.transpose();
    }
  }
}

Path ProjectedStart(const Problem& problem, int num_waypoints) {
  Path path = StraightLineAt(problem, num_waypoints);
  ProjectOntoNearestFaces(problem, &path);
  return path;
}

std::vector<Path> PushOutPaths(const Problem& problem, int num_waypoints,
                               int directions) {
  const Solid& solid = *problem.solid;
  const Path straight = StraightLineAt(problem, num_waypoints);
  std::vector<Path> paths{straight};
  Path nearest = straight;
  for (int i = 1; i + 1 < num_waypoints; ++i) {
    const Vec3 p = straight.row(i).transpose();
    nearest.row(i) = solid.ProjectOutside(p).transpose();
  }
  paths.push_back(nearest);
  // Pushed out sideways, one side of the chord each.
  Vec3 a, b;
  PerpendicularPair((problem.goal - problem.start).normalized(), &a, &b);
  const double margin = 1e-6 * problem.Size();
  for (int k = 0; k < directions; ++k) {
    const double angle = 2.0 * M_PI * k / directions;
    const Vec3 u = std::cos(angle) * a + std::sin(angle) * b;
    Path path = straight;
    bool escaped = true;
    for (int i = 1; i + 1 < num_waypoints; ++i) {
      const Vec3 p = straight.row(i).transpose();
      const double t = solid.ExitDistance(p, u);
      if (!std::isfinite(t)) {
        escaped = false;
        break;
      }
      if (t > 0.0) path.row(i) = (p + (t + margin) * u).transpose();
    }
    if (escaped) paths.push_back(path);
  }
  return paths;
}

Path WarmStart(const Problem& problem, const Path& given) {
  if (given.rows() != problem.num_waypoints || !given.allFinite()) {
    throw InputError(
        "init", "expected " + std::to_string(problem.num_waypoints) +
                    " finite waypoints, got " + std::to_string(given.rows()));
  }
  Path path = given;
  path.row(0) = problem.start.transpose();
  path.row(path.rows() - 1) = problem.goal.transpose();
  return path;
}

}  // namespace bladepath::search
