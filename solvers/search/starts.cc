#include "solvers/search/starts.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "solvers/search/resample.h"

namespace bladepath::search {

bool HasSplit(const Solid& solid, const Eigen::Ref<const Path>& path,
              double length_ratio, double depth_ratio) {
  double total = 0.0;
  for (int i = 0; i + 1 < path.rows(); ++i) {
    total += (path.row(i + 1) - path.row(i)).norm();
  }
  const double mean = total / (path.rows() - 1);
  for (int i = 0; i + 1 < path.rows(); ++i) {
    const double d = (path.row(i + 1) - path.row(i)).norm();
    if (d <= length_ratio * mean) continue;
    const Vec3 mid = 0.5 * (path.row(i) + path.row(i + 1)).transpose();
    if (solid.Penetration(mid) > depth_ratio * d) return true;
  }
  return false;
}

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

std::vector<Path> DetourPaths(const Problem& problem, int num_waypoints) {
  const Vec3 chord = (problem.goal - problem.start).normalized();
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(chord[k]) < std::abs(chord[axis])) axis = k;
  }
  Vec3 u = Vec3::Unit(axis) - chord[axis] * chord;
  u.normalize();
  const Vec3 v = chord.cross(u);
  const double offset = 0.5 * problem.Size();
  const Vec3 mid = 0.5 * (problem.start + problem.goal);
  std::vector<Path> paths;
  for (const Vec3& d : {u, Vec3(-u), v, Vec3(-v)}) {
    const Vec3 m = mid + offset * d;
    const double l1 = (m - problem.start).norm();
    const double l2 = (problem.goal - m).norm();
    Path path(num_waypoints, 3);
    for (int i = 0; i < num_waypoints; ++i) {
      const double s = (l1 + l2) * i / (num_waypoints - 1);
      const Vec3 p = s <= l1
                         ? Vec3(problem.start + (s / l1) * (m - problem.start))
                         : Vec3(m + ((s - l1) / l2) * (problem.goal - m));
      path.row(i) = p.transpose();
    }
    path.row(0) = problem.start.transpose();
    path.row(num_waypoints - 1) = problem.goal.transpose();
    ProjectOntoNearestFaces(problem, &path);
    paths.push_back(std::move(path));
  }
  return paths;
}

Path EvenlySpaced(const Problem& problem, const Eigen::Ref<const Path>& path) {
  Path out = ResampleByLength(path, static_cast<int>(path.rows()));
  ProjectOntoNearestFaces(problem, &out);
  return out;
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
