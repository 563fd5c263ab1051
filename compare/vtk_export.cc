#include "compare/vtk_export.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_map>

namespace bladepath::compare {
namespace {

// > 0 inside: the solid is the intersection of F_m > 0.
double Inside(const Solid& solid, const Vec3& p) {
  double g = std::numeric_limits<double>::infinity();
  for (int m = 0; m < solid.num_faces(); ++m) {
    g = std::min(g, solid.face(m).Value(p));
  }
  return g;
}

// The six tetrahedra of a cube that share its main diagonal (corner 0 to
// corner 7): neighbouring cubes then cut their common faces the same way, so
// the surface has no cracks. Corner c is at offset (c & 1, c >> 1 & 1, c >> 2).
constexpr int kTets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7},
                             {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};

struct Edge {
  int64_t a, b;
  bool operator==(const Edge& o) const { return a == o.a && b == o.b; }
};
struct EdgeHash {
  size_t operator()(const Edge& e) const {
    return std::hash<int64_t>()(e.a * 1000003 + e.b);
  }
};

class Tessellator {
 public:
  Tessellator(const Solid& solid, int cells) : solid_(solid), n_(cells) {
    const BoundingBox& box = solid.bounding_box();
    // A margin on each side so that the surface closes, and grid planes off
    // the box's own planes, where flat faces lie: a grid point exactly on
    // the boundary would give degenerate triangles.
    for (int a = 0; a < 3; ++a) {
      const double extent = std::max(box.max[a] - box.min[a], 1e-12);
      step_[a] = extent / (n_ - 2);
      origin_[a] = box.min[a] - 0.75 * step_[a];
    }
    values_.resize(static_cast<size_t>(n_ + 1) * (n_ + 1) * (n_ + 1));
    for (int k = 0; k <= n_; ++k)
      for (int j = 0; j <= n_; ++j)
        for (int i = 0; i <= n_; ++i) values_[Index(i, j, k)] = Value(i, j, k);
  }

  SurfaceMesh Run() {
    for (int k = 0; k < n_; ++k)
      for (int j = 0; j < n_; ++j)
        for (int i = 0; i < n_; ++i) Cube(i, j, k);
    return std::move(mesh_);
  }

 private:
  int64_t Index(int i, int j, int k) const {
    return (static_cast<int64_t>(k) * (n_ + 1) + j) * (n_ + 1) + i;
  }
  Vec3 Point(int64_t index) const {
    const int i = static_cast<int>(index % (n_ + 1));
    const int j = static_cast<int>(index / (n_ + 1) % (n_ + 1));
    const int k = static_cast<int>(index / (int64_t(n_ + 1) * (n_ + 1)));
    return origin_ + Vec3(i * step_[0], j * step_[1], k * step_[2]);
  }
  double Value(int i, int j, int k) const {
    return Inside(solid_, Point(Index(i, j, k)));
  }
  bool In(int64_t index) const { return values_[index] > 0.0; }

  // The boundary point on the edge between grid points a (inside) and b.
  int EdgeVertex(int64_t a, int64_t b) {
    const Edge key{std::min(a, b), std::max(a, b)};
    const auto found = edges_.find(key);
    if (found != edges_.end()) return found->second;
    Vec3 in = Point(a), out = Point(b);
    for (int it = 0; it < 60; ++it) {
      const Vec3 mid = 0.5 * (in + out);
      if (mid == in || mid == out) break;
      (Inside(solid_, mid) > 0.0 ? in : out) = mid;
    }
    const int id = static_cast<int>(mesh_.vertices.size());
    mesh_.vertices.push_back(0.5 * (in + out));
    edges_.emplace(key, id);
    return id;
  }

  // Orders a-b-c so that its normal points away from `inner`, a grid point
  // inside the solid whose edges carry the triangle's vertices.
  void Triangle(int a, int b, int c, int64_t inner) {
    const Vec3& pa = mesh_.vertices[a];
    const Vec3 normal = (mesh_.vertices[b] - pa).cross(mesh_.vertices[c] - pa);
    if (normal.dot(Point(inner) - pa) > 0.0) std::swap(b, c);
    mesh_.triangles.push_back({a, b, c});
  }

  void Cube(int i, int j, int k) {
    int64_t corner[8];
    for (int c = 0; c < 8; ++c) {
      corner[c] = Index(i + (c & 1), j + (c >> 1 & 1), k + (c >> 2));
    }
    for (const auto& tet : kTets) {
      std::vector<int64_t> in, out;
      for (int v : tet) (In(corner[v]) ? in : out).push_back(corner[v]);
      if (in.empty() || out.empty()) continue;
      if (in.size() == 1 || out.size() == 1) {
        const bool lone_in = in.size() == 1;
        const int64_t lone = lone_in ? in[0] : out[0];
        const std::vector<int64_t>& rest = lone_in ? out : in;
        int v[3];
        for (int r = 0; r < 3; ++r) {
          v[r] =
              lone_in ? EdgeVertex(lone, rest[r]) : EdgeVertex(rest[r], lone);
        }
        Triangle(v[0], v[1], v[2], in[0]);
      } else {
        // Two in, two out: the cut is a quadrilateral a-b-c-d.
        const int a = EdgeVertex(in[0], out[0]), b = EdgeVertex(in[0], out[1]);
        const int c = EdgeVertex(in[1], out[1]), d = EdgeVertex(in[1], out[0]);
        Triangle(a, b, c, in[0]);
        Triangle(a, c, d, in[1]);
      }
    }
  }

  const Solid& solid_;
  const int n_;
  Vec3 origin_, step_;
  std::vector<double> values_;
  std::unordered_map<Edge, int, EdgeHash> edges_;
  SurfaceMesh mesh_;
};

void AppendDouble(std::string* out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g ", v);
  *out += buf;
}

}  // namespace

SurfaceMesh TessellateBoundary(const Solid& solid, int cells) {
  if (cells < 4 || cells > 1024) {
    throw InputError("--cells", "must be between 4 and 1024");
  }
  return Tessellator(solid, cells).Run();
}

std::string PolyDataXml(const SurfaceMesh& surface,
                        const std::vector<LabelledPath>& paths) {
  size_t num_points = surface.vertices.size();
  for (const LabelledPath& p : paths) num_points += p.path.rows();
  std::string xml =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"PolyData\" version=\"0.1\" "
      "byte_order=\"LittleEndian\">\n";
  for (size_t i = 0; i < paths.size(); ++i) {
    xml += "<!-- path " + std::to_string(i) + ": " + paths[i].label + " -->\n";
  }
  xml += "<PolyData>\n<Piece NumberOfPoints=\"" + std::to_string(num_points) +
         "\" NumberOfVerts=\"" + std::to_string(paths.size()) +
         "\" NumberOfLines=\"" + std::to_string(paths.size()) +
         "\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
         std::to_string(surface.triangles.size()) + "\">\n";
  xml +=
      "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
      "format=\"ascii\">\n";
  for (const Vec3& v : surface.vertices) {
    for (int a = 0; a < 3; ++a) AppendDouble(&xml, v[a]);
    xml += "\n";
  }
  for (const LabelledPath& p : paths) {
    for (int i = 0; i < p.path.rows(); ++i) {
      for (int a = 0; a < 3; ++a) AppendDouble(&xml, p.path(i, a));
      xml += "\n";
    }
  }
  xml += "</DataArray>\n</Points>\n";
  // Each path's waypoints as one poly-vertex cell and as one polyline.
  std::string connectivity, offsets;
  int64_t first = static_cast<int64_t>(surface.vertices.size()), end = 0;
  for (const LabelledPath& p : paths) {
    for (int i = 0; i < p.path.rows(); ++i) {
      connectivity += std::to_string(first + i) + " ";
    }
    first += p.path.rows();
    end += p.path.rows();
    offsets += std::to_string(end) + " ";
  }
  const std::string cells_head =
      "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  const std::string offsets_head =
      "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
      "format=\"ascii\">\n";
  xml += "<Verts>\n" + cells_head + connectivity + "\n" + offsets_head +
         offsets + "\n</DataArray>\n</Verts>\n";
  xml += "<Lines>\n" + cells_head + connectivity + "\n" + offsets_head +
         offsets + "\n</DataArray>\n</Lines>\n";
  xml += "<Polys>\n" + cells_head;
  for (const auto& t : surface.triangles) {
    xml += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " +
           std::to_string(t[2]) + "\n";
  }
  xml += offsets_head;
  for (size_t t = 1; t <= surface.triangles.size(); ++t) {
    xml += std::to_string(3 * t) + (t % 16 ? " " : "\n");
  }
  xml += "\n</DataArray>\n</Polys>\n";
  // Cell data in VTK's cell order: verts, lines, then polys.
  xml +=
      "<CellData Scalars=\"path\">\n<DataArray type=\"Int32\" "
      "Name=\"path\" format=\"ascii\">\n";
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < paths.size(); ++i) xml += std::to_string(i) + " ";
  }
  for (size_t t = 0; t < surface.triangles.size(); ++t) {
    xml += (t % 32 == 31) ? "-1\n" : "-1 ";
  }
  xml += "\n</DataArray>\n</CellData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return xml;
}

}  // namespace bladepath::compare
