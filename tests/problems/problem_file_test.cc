// Problem-file validation: every fault is an InputError naming its field.
#include <gtest/gtest.h>

#include <fstream>

#include "problems/problem.h"
#include "problems/result_io.h"
#include "solvers/registry.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

nlohmann::json Root() {
  std::ifstream in(testing::SourcePath("problems/root.json"));
  return nlohmann::json::parse(in);
}

struct BadCase {
  std::string label;
  std::function<void(nlohmann::json&)> edit;
  std::string field;  // the field the message must name
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.label; }

class ProblemValidation : public ::testing::TestWithParam<BadCase> {};

TEST_P(ProblemValidation, NamesTheField) {
  nlohmann::json j = Root();
  GetParam().edit(j);
  try {
    ParseProblem(j);
    FAIL() << "accepted: " << j.dump();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), GetParam().field) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInfinity = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    Faults, ProblemValidation,
    ::testing::Values(
        BadCase{"missing_name", [](auto& j) { j.erase("name"); }, "name"},
        BadCase{"unknown_key", [](auto& j) { j["wayponts"] = 3; }, "wayponts"},
        BadCase{"windio_file_missing",
                [](auto& j) {
                  j["solid"] = {{"type", "windio_blade"},
                                {"file", "no-such-blade.yaml"},
                                {"span", {0.3, 0.5}}};
                },
                "solid.file"},
        BadCase{"unknown_solid_key", [](auto& j) { j["solid"]["radus"] = 1; },
                "solid.radus"},
        BadCase{"missing_radius", [](auto& j) { j["solid"].erase("radius"); },
                "solid.radius"},
        BadCase{"radius_string", [](auto& j) { j["solid"]["radius"] = "1"; },
                "solid.radius"},
        BadCase{"radius_nan", [](auto& j) { j["solid"]["radius"] = kNan; },
                "solid.radius"},
        BadCase{"start_huge", [](auto& j) { j["start"][2] = 1e300; }, "start"},
        BadCase{"waypoints_string", [](auto& j) { j["waypoints"] = "30"; },
                "waypoints"},
        BadCase{"radius_zero", [](auto& j) { j["solid"]["radius"] = 0.0; },
                "solid.radius"},
        BadCase{"radius_negative", [](auto& j) { j["solid"]["radius"] = -1.0; },
                "solid.radius"},
        BadCase{"z_order", [](auto& j) { j["solid"]["z_min"] = 5.0; },
                "solid.z_min"},
        BadCase{"start_inf", [](auto& j) { j["start"][1] = kInfinity; },
                "start[1]"},
        BadCase{"start_short",
                [](auto& j) {
                  j["start"] = {1.0, 0.0};
                },
                "start"},
        BadCase{"start_off", [](auto& j) { j["start"][0] = 1.2; }, "start"},
        BadCase{"goal_inside",
                [](auto& j) {
                  j["goal"] = {0.0, 0.0, 1.0};
                },
                "goal"},
        BadCase{"goal_is_start", [](auto& j) { j["goal"] = j["start"]; },
                "goal"},
        BadCase{"waypoints_two", [](auto& j) { j["waypoints"] = 2; },
                "waypoints"},
        BadCase{"waypoints_huge", [](auto& j) { j["waypoints"] = 10000000; },
                "waypoints"},
        BadCase{"waypoints_fraction", [](auto& j) { j["waypoints"] = 3.5; },
                "waypoints"},
        BadCase{"feasibility", [](auto& j) { j["feasibility"] = "inside"; },
                "feasibility"},
        BadCase{"unknown_type", [](auto& j) { j["solid"]["type"] = "sphere"; },
                "solid.type"},
        BadCase{"options_solver",
                [](auto& j) {
                  j["options"] = {{"snopt", {}}};
                },
                "options.snopt"},
        BadCase{"cone_apex",
                [](auto& j) {
                  j["solid"] = {{"type", "elliptic_cone"},
                                {"semi_axis_a", 1.0},
                                {"semi_axis_b", 0.5},
                                {"apex_z", 2.0},
                                {"z_min", 0.0},
                                {"z_max", 2.5}};
                },
                "solid.z_max"},
        BadCase{"cone_axis",
                [](auto& j) {
                  j["solid"] = {{"type", "elliptic_cone"},
                                {"semi_axis_a", 1.0},
                                {"semi_axis_b", -0.5},
                                {"apex_z", 4.0},
                                {"z_min", 0.0},
                                {"z_max", 2.5}};
                },
                "solid.semi_axis_b"},
        BadCase{"degenerate_face",
                [](auto& j) {
                  j["solid"] = {{"type", "quadrics"},
                                {"faces",
                                 {{{"name", "f"},
                                   {"A", {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
                                   {"b", {0, 0, 0}},
                                   {"c", 1.0}}}}};
                },
                "solid.faces[0]"},
        BadCase{"empty_intersection",
                [](auto& j) {
                  j["solid"] = {{"type", "quadrics"},
                                {"faces",
                                 {{{"name", "x>1"},
                                   {"A", {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
                                   {"b", {1, 0, 0}},
                                   {"c", -1.0}},
                                  {{"name", "x<-1"},
                                   {"A", {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
                                   {"b", {-1, 0, 0}},
                                   {"c", -1.0}}}}};
                },
                "solid.faces"},
        BadCase{"unbounded",
                [](auto& j) {
                  j["solid"] = {{"type", "quadrics"},
                                {"faces",
                                 {{{"name", "half"},
                                   {"A", {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}},
                                   {"b", {1, 0, 0}},
                                   {"c", 0.0}}}}};
                },
                "solid.faces"},
        BadCase{"A_shape",
                [](auto& j) {
                  j["solid"] = {{"type", "quadrics"},
                                {"faces",
                                 {{{"name", "f"},
                                   {"A", {1, 2}},
                                   {"b", {0, 0, 0}},
                                   {"c", 1.0}}}}};
                },
                "solid.faces[0].A"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      return info.param.label;
    });

// A number too large for a double is a fault of the file, not a crash.
TEST(ProblemFile, OverflowingNumberIsAnInputError) {
  std::string text = Root().dump();
  text.replace(text.find("\"radius\":0.95"), 12, "\"radius\":1e400");
  const std::string path = ::testing::TempDir() + "/overflow.json";
  std::ofstream(path) << text;
  try {
    LoadProblem(path);
    FAIL() << "accepted " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "problem");
    EXPECT_NE(std::string(e.what()).find("1e400"), std::string::npos)
        << e.what();
  }
}

TEST(ProblemFile, DefaultPartsLoadAndRoundTripAsQuadrics) {
  for (const char* part : {"root", "middle", "tip"}) {
    const Problem p = LoadProblem(
        testing::SourcePath(std::string("problems/") + part + ".json"));
    const Problem q = ParseProblem(ProblemToJson(p, /*as_quadrics=*/true));
    EXPECT_EQ(q.solid->num_faces(), p.solid->num_faces());
    for (const Vec3& x : {Vec3(0.1, 0.05, 1.0), Vec3(2.0, -1.0, 0.3)}) {
      for (int m = 0; m < p.solid->num_faces(); ++m) {
        EXPECT_NEAR(q.solid->face(m).Value(x), p.solid->face(m).Value(x),
                    1e-12);
      }
    }
    EXPECT_EQ(ProblemToJson(ParseProblem(ProblemToJson(p))), ProblemToJson(p));
  }
}

TEST(ProblemFile, StartAndGoalOnCurvedFacesAndLineCrossesSolid) {
  for (const char* part : {"root", "middle", "tip"}) {
    const Problem p = LoadProblem(
        testing::SourcePath(std::string("problems/") + part + ".json"));
    const Path line = StraightLinePath(p);
    bool crosses = false;
    for (int i = 0; i < line.rows(); ++i)
      crosses |= p.solid->Inside(line.row(i).transpose());
    EXPECT_TRUE(crosses) << part;
    for (const Vec3& end : {p.start, p.goal}) {
      const int m = p.solid->NearestFace(end);
      EXPECT_NE(p.solid->face(m).quadric()->A.norm(), 0.0)
          << part << " end on a plane";
    }
  }
}

TEST(ResultJson, RoundTripsThroughInit) {
  const Problem p = LoadProblem(testing::SourcePath("problems/middle.json"));
  const std::unique_ptr<Solver> solver = MakeSolver("straight");
  const SolveResult r = solver->Solve(p, BuildRequest(p, *solver, {}));
  const std::string path = ::testing::TempDir() + "/result.json";
  WriteFileAtomically(path, DumpJson(ResultToJson(p, "straight", r)));
  const Path back = LoadInitialPath(path, p);
  EXPECT_EQ(back, r.waypoints);  // bit-exact: round-trip precision
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"problem", "solver", "status", "energy", "length",
                          "max_penetration", "max_surface_gap", "iterations",
                          "wall_time_ms", "waypoints", "options", "details"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["energy"].get<double>(), r.metrics.energy);
}

TEST(Options, UnknownKeysAndBadValuesAreErrors) {
  const Problem p = LoadProblem(testing::SourcePath("problems/root.json"));
  const std::unique_ptr<Solver> solver = MakeSolver("straight");
  EXPECT_THROW(BuildRequest(p, *solver, {{"max_iteration", "3"}}), InputError);
  EXPECT_THROW(BuildRequest(p, *solver, {{"max_iterations", "x"}}), InputError);
  EXPECT_THROW(BuildRequest(p, *solver, {{"max_time_s", "-1"}}), InputError);
  EXPECT_THROW(BuildRequest(p, *solver, {{"straight.foo", "1"}}), InputError);
  EXPECT_THROW(BuildRequest(p, *solver, {{"snopt.foo", "1"}}), InputError);
  const SolveRequest r = BuildRequest(
      p, *solver, {{"max_iterations", "7"}, {"tolerance", "1e-6"}});
  EXPECT_EQ(r.common.max_iterations, 7);
  EXPECT_EQ(r.common.tolerance, 1e-6);
  EXPECT_THROW(MakeSolver("snopt"), InputError);
}

}  // namespace
}  // namespace bladepath
