#include "solvers/search/surface_path.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <utility>
#include <vector>

#include "solvers/search/resample.h"

namespace bladepath::search {

namespace {

// The 16 neighbours of a grid point: every step (du, dv) with |du|, |dv| <=
// 2 and no common divisor, so the graph's paths run in 16 directions.
constexpr int kSteps[16][2] = {
    {1, 0}, {-1, 0}, {0, 1},  {0, -1},  {1, 1}, {1, -1}, {-1, 1}, {-1, -1},
    {2, 1}, {2, -1}, {-2, 1}, {-2, -1}, {1, 2}, {1, -2}, {-1, 2}, {-1, -2}};

// p is on no face's outer side but `face`'s, to within tol: a point of that
// face is then on the solid's boundary (not past a cutting plane).
bool WithinOtherFaces(const Solid& solid, int face, const Vec3& p, double tol) {
  for (int m = 0; m < solid.num_faces(); ++m) {
    if (m != face && !(solid.face(m).Value(p) >= -tol)) return false;
  }
  return true;
}

// The grid's points, each computed and checked once, on first use.
class Nodes {
 public:
  Nodes(const Solid& solid, int face, const SurfaceGrid& grid, double tol)
      : solid_(solid),
        face_(face),
        grid_(grid),
        tol_(tol),
        point_(static_cast<size_t>(grid.nu) * grid.nv),
        state_(point_.size(), kUnknown) {}

  int size() const { return static_cast<int>(point_.size()); }
  int index(int i, int j) const { return j * grid_.nu + i; }
  const Vec3& point(int k) {
    Check(k);
    return point_[k];
  }
  // On the solid's boundary: not beyond another face (a cutting plane).
  bool valid(int k) {
    Check(k);
    return state_[k] == kValid;
  }
  int evaluated() const { return evaluated_; }

 private:
  enum State : char { kUnknown, kValid, kInvalid };
  void Check(int k) {
    if (state_[k] != kUnknown) return;
    ++evaluated_;
    const Vec3 p = grid_.Point(k % grid_.nu, k / grid_.nu);
    point_[k] = p;
    const bool ok = std::isfinite(p.squaredNorm()) &&
                    WithinOtherFaces(solid_, face_, p, tol_);
    state_[k] = ok ? kValid : kInvalid;
  }

  const Solid& solid_;
  const int face_;
  const SurfaceGrid& grid_;
  const double tol_;
  std::vector<Vec3> point_;
  std::vector<char> state_;
  int evaluated_ = 0;
};

// The neighbour of node (i, j) one step away, or -1 off the grid.
int Neighbour(const SurfaceGrid& g, int i, int j, const int step[2]) {
  int a = i + step[0];
  const int b = j + step[1];
  if (b < 0 || b >= g.nv) return -1;
  if (a < 0 || a >= g.nu) {
    if (!g.periodic_u) return -1;
    a = (a + g.nu) % g.nu;
  }
  return b * g.nu + a;
}

// The valid node nearest p: the best of a coarse sample, then downhill over
// neighbours until none is nearer.
int NearestNode(const SurfaceGrid& g, Nodes* nodes, const Vec3& p) {
  const int di = std::max(1, g.nu / 16), dj = std::max(1, g.nv / 64);
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  const auto consider = [&](int k) {
    if (k < 0 || !nodes->valid(k)) return false;
    const double d2 = (nodes->point(k) - p).squaredNorm();
    if (d2 >= best_d2) return false;
    best_d2 = d2;
    best = k;
    return true;
  };
  for (int j = 0; j < g.nv; j += dj) {
    for (int i = 0; i < g.nu; i += di) consider(nodes->index(i, j));
  }
  for (bool moved = best >= 0; moved;) {
    moved = false;
    const int i = best % g.nu, j = best / g.nu;
    for (const auto& step : kSteps) moved |= consider(Neighbour(g, i, j, step));
  }
  return best;
}

}  // namespace

SurfacePath ShortestSurfacePath(const Problem& problem,
                                const SurfacePathSettings& s) {
  SurfacePath out;
  const int n = s.num_waypoints > 0 ? s.num_waypoints : problem.num_waypoints;
  const Solid& solid = *problem.solid;
  const BoundingBox& box = solid.bounding_box();
  const double spacing = s.spacing_ratio * problem.Size();
  std::unique_ptr<SurfaceGrid> grid;
  int face = -1;
  for (int m = 0; m < solid.num_faces() && !grid; ++m) {
    grid = solid.face(m).SampleGrid(box.min, box.max, spacing);
    face = m;
  }
  if (!grid || grid->nu < 2 || grid->nv < 2) return out;
  const SurfaceGrid& g = *grid;
  const double tol = 1e-9 * problem.Size();
  Nodes nodes(solid, face, g, tol);
  const int source = NearestNode(g, &nodes, problem.start);
  const int target = NearestNode(g, &nodes, problem.goal);
  if (source < 0 || target < 0) return out;
  // A* with the straight distance to the target node: edges are straight
  // distances too, so it never overestimates.
  const Vec3 goal = nodes.point(target);
  std::vector<double> dist(nodes.size(),
                           std::numeric_limits<double>::infinity());
  std::vector<int> parent(nodes.size(), -1);
  std::vector<char> done(nodes.size(), 0);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  dist[source] = 0.0;
  open.emplace((nodes.point(source) - goal).norm(), source);
  while (!open.empty()) {
    const int k = open.top().second;
    open.pop();
    if (done[k]) continue;
    done[k] = 1;
    ++out.visited;
    if (k == target) break;
    const int i = k % g.nu, j = k / g.nu;
    for (const auto& step : kSteps) {
      const int q = Neighbour(g, i, j, step);
      if (q < 0 || done[q] || !nodes.valid(q)) continue;
      const Vec3& x = nodes.point(q);
      const double d = dist[k] + (x - nodes.point(k)).norm();
      if (d < dist[q]) {
        dist[q] = d;
        parent[q] = k;
        open.emplace(d + (x - goal).norm(), q);
      }
    }
  }
  if (!done[target]) return out;
  std::vector<Vec3> polyline = {problem.goal};
  for (int k = target; k >= 0; k = parent[k]) {
    polyline.push_back(nodes.point(k));
  }
  polyline.push_back(problem.start);
  std::reverse(polyline.begin(), polyline.end());
  Path grid_path(static_cast<int>(polyline.size()), 3);
  for (size_t k = 0; k < polyline.size(); ++k) {
    grid_path.row(static_cast<int>(k)) = polyline[k].transpose();
  }
  out.path = ResampleByLength(grid_path, n);
  // Each waypoint lies on a chord between two grid points, next to the
  // face: Newton along its gradient puts it on the face, and only where
  // that leaves the solid's boundary (past another face) does the general
  // projection run.
  const Face& f = solid.face(face);
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 p = out.path.row(i).transpose();
    Vec3 q = ProjectAlongGradient(f, p);
    if (!(std::abs(f.Value(q)) <= tol &&
          WithinOtherFaces(solid, face, q, tol))) {
      q = solid.ProjectOntoBoundary(p);
    }
    out.path.row(i) = q.transpose();
  }
  for (size_t k = 1; k < polyline.size(); ++k) {
    out.length += (polyline[k] - polyline[k - 1]).norm();
  }
  out.run = true;
  out.face = face;
  out.nodes = nodes.evaluated();
  return out;
}

nlohmann::json SurfacePathDetails(const SurfacePath& r) {
  return {{"run", r.run},
          {"face", r.face},
          {"nodes", r.nodes},
          {"visited", r.visited},
          {"length", r.length}};
}

}  // namespace bladepath::search
