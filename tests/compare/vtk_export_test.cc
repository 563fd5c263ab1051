// The boundary tessellation behind `bladepath export`: closed, outward,
// on the boundary, and with the closed-form area and volume of a cylinder.
#include "compare/vtk_export.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "tests/test_util.h"

namespace bladepath::compare {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct MeshMeasures {
  double area = 0.0, volume = 0.0;
  int open_edges = 0;      // directed edges without their reverse
  int repeated_edges = 0;  // directed edges used twice (flipped triangles)
};

MeshMeasures Measure(const SurfaceMesh& mesh) {
  MeshMeasures m;
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]],
               &c = mesh.vertices[t[2]];
    m.area += 0.5 * (b - a).cross(c - a).norm();
    m.volume += a.dot(b.cross(c)) / 6.0;  // divergence theorem
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    if (count > 1) ++m.repeated_edges;
    if (!directed.count({edge.second, edge.first})) ++m.open_edges;
  }
  return m;
}

TEST(VtkExport, CylinderMeshIsClosedOutwardAndOnTheBoundary) {
  const double r = 0.95;
  const Problem problem =
      ParseProblem(bladepath::testing::CylinderProblemJson(r, 1.0, 1.0, 10));
  const Solid& solid = *problem.solid;
  const double height =
      solid.bounding_box().max.z() - solid.bounding_box().min.z();
  const SurfaceMesh mesh = TessellateBoundary(solid, 48);
  ASSERT_GT(mesh.triangles.size(), 1000u);
  const MeshMeasures m = Measure(mesh);
  EXPECT_EQ(m.open_edges, 0);
  EXPECT_EQ(m.repeated_edges, 0);
  double worst = 0.0;
  for (const Vec3& v : mesh.vertices) {
    worst = std::max(worst, solid.BoundaryDistance(v));
  }
  EXPECT_LT(worst, 1e-9);
  // Chords of a 48-cell grid: area and volume within 2 % of the closed form,
  // and the volume positive only if every normal points outwards.
  const double area = 2 * kPi * r * height + 2 * kPi * r * r;
  const double volume = kPi * r * r * height;
  EXPECT_NEAR(m.area / area, 1.0, 0.02);
  EXPECT_NEAR(m.volume / volume, 1.0, 0.02);
}

TEST(VtkExport, MiddlePartMeshIsClosed) {
  const Problem problem =
      LoadProblem(bladepath::testing::SourcePath("problems/middle.json"));
  const SurfaceMesh mesh = TessellateBoundary(*problem.solid, 32);
  const MeshMeasures m = Measure(mesh);
  EXPECT_EQ(m.open_edges, 0);
  EXPECT_EQ(m.repeated_edges, 0);
  EXPECT_GT(m.volume, 0.0);
}

TEST(VtkExport, PolyDataCountsMatchTheMeshAndPaths) {
  SurfaceMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  mesh.triangles = {{0, 1, 2}};
  Path path(4, 3);
  path << 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0, 4;
  const std::string xml = PolyDataXml(mesh, {{"ipopt", path}});
  EXPECT_NE(xml.find("NumberOfPoints=\"7\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("NumberOfPolys=\"1\""), std::string::npos);
  EXPECT_NE(xml.find("NumberOfLines=\"1\""), std::string::npos);
  EXPECT_NE(xml.find("3 4 5 6"), std::string::npos);  // the path's points
  EXPECT_NE(xml.find("path 0: ipopt"), std::string::npos);
}

TEST(VtkExport, CellCountOutOfRangeNamesTheOption) {
  const Problem problem =
      LoadProblem(bladepath::testing::SourcePath("problems/root.json"));
  EXPECT_THROW(
      {
        try {
          TessellateBoundary(*problem.solid, 2);
        } catch (const InputError& e) {
          EXPECT_EQ(e.field(), "--cells");
          throw;
        }
      },
      InputError);
}

}  // namespace
}  // namespace bladepath::compare
