// The solid-type registry (problems/solid_registry.h). This executable names
// no blade symbol: windio_blade is registered only because bladepath::compare
// links bladepath::blade as a whole archive, which is what these tests check
// survives the static link.
#include "problems/solid_registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "problems/json_fields.h"
#include "problems/problem.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

const std::vector<std::string> kBuiltIn = {"cambered_segment", "cylinder",
                                           "elliptic_cone", "quadrics",
                                           "windio_blade"};

bool Registered(const std::string& name) {
  for (const std::string& n : SolidTypeNames()) {
    if (n == name) return true;
  }
  return false;
}

TEST(SolidRegistry, HoldsTheQuadricAndBladeTypes) {
  for (const std::string& name : kBuiltIn) {
    EXPECT_TRUE(Registered(name)) << name;
    ASSERT_NE(FindSolidType(name), nullptr) << name;
    EXPECT_NE(FindSolidType(name)->make, nullptr) << name;
  }
  // Only the blade has surface coordinates.
  EXPECT_NE(FindSolidType("windio_blade")->surface_point, nullptr);
  EXPECT_EQ(FindSolidType("cylinder")->surface_point, nullptr);
  EXPECT_EQ(FindSolidType("no_such_type"), nullptr);
  const std::vector<std::string> names = SolidTypeNames();
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
}

TEST(SolidRegistry, UnknownTypeNamesTheFieldAndListsTheTypes) {
  const nlohmann::json j = {{"type", "torus"}, {"radius", 1.0}};
  try {
    MakeSolid(j, "solid");
    FAIL() << "accepted a torus";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "solid.type");
    const std::string what = e.what();
    EXPECT_NE(what.find("'torus'"), std::string::npos) << what;
    for (const std::string& name : SolidTypeNames()) {
      EXPECT_NE(what.find(name), std::string::npos) << name << ": " << what;
    }
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
}

TEST(SolidRegistry, LoadsABladeProblemWithSurfaceCoordinates) {
  const Problem p =
      LoadProblem(testing::SourcePath("problems/blades/suction-side-N25.json"));
  EXPECT_EQ(p.solid->type(), "windio_blade");
  EXPECT_EQ(p.solid->num_faces(), 3);
  // Surface coordinates resolve to points on the boundary.
  EXPECT_LT(p.solid->BoundaryDistance(p.start), 1e-9);
  EXPECT_LT(p.solid->BoundaryDistance(p.goal), 1e-9);
  EXPECT_GT((p.goal - p.start).norm(), 0.1);
}

TEST(SolidRegistry, SurfaceCoordinatesNeedATypeThatHasThem) {
  nlohmann::json j = {
      {"name", "c"},
      {"solid",
       {{"type", "cylinder"}, {"radius", 1.0}, {"z_min", 0.0}, {"z_max", 3.0}}},
      {"start", {{"s", 0.3}, {"side", "suction"}, {"x_c", 0.3}}},
      {"goal", {-1.0, 0.0, 2.0}},
      {"waypoints", 10},
      {"feasibility", "outside"}};
  try {
    ParseProblem(j);
    FAIL() << "accepted surface coordinates on a cylinder";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "start");
    const std::string what = e.what();
    EXPECT_NE(what.find("windio_blade"), std::string::npos) << what;
    EXPECT_NE(what.find("cylinder"), std::string::npos) << what;
  }
}

// A type registered from outside problems/ is built like the built-in ones.
std::shared_ptr<const Solid> MakeUnitCylinder(const nlohmann::json& j,
                                              const std::string& field,
                                              const std::string& base_dir) {
  CheckKeys(j, field, {"type"});
  return MakeSolid(
      {{"type", "cylinder"}, {"radius", 1.0}, {"z_min", 0.0}, {"z_max", 1.0}},
      field, base_dir);
}

TEST(SolidRegistry, RegistersANewTypeOnceOnly) {
  RegisterSolidType("unit_cylinder", SolidType{MakeUnitCylinder});
  RegisterSolidType("unit_cylinder", SolidType{MakeUnitCylinder});  // no-op
  EXPECT_TRUE(Registered("unit_cylinder"));
  const auto solid = MakeSolid({{"type", "unit_cylinder"}}, "solid");
  EXPECT_EQ(solid->type(), "cylinder");
  EXPECT_NEAR(solid->BoundaryDistance(Vec3(2.0, 0.0, 0.5)), 1.0, 1e-12);
  // A second library claiming a taken name is a programming error.
  EXPECT_THROW(RegisterSolidType("cylinder", SolidType{MakeUnitCylinder}),
               std::logic_error);
  EXPECT_THROW(RegisterSolidType("", SolidType{MakeUnitCylinder}),
               std::logic_error);
  EXPECT_THROW(RegisterSolidType("no_factory", SolidType{}), std::logic_error);
}

}  // namespace
}  // namespace bladepath
