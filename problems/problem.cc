#include "problems/problem.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "problems/json_fields.h"
#include "problems/solid_registry.h"

namespace bladepath {
namespace {

// Solvers whose settings a problem file may carry under "options", and
// "search", the shared search options of every solver that runs it.
const std::set<std::string> kSolverSections = {"straight", "nn_sa", "ipopt",
                                               "ceres", "search"};

void CheckOnBoundary(const Problem& problem, const Vec3& p,
                     const std::string& key) {
  const double d = problem.solid->BoundaryDistance(p);
  const double tol = 1e-6 * problem.Size();
  if (!(d <= tol)) {
    char msg[160];
    std::snprintf(msg, sizeof msg,
                  "is %.6g m off the solid's boundary (tolerance %.3g m)%s", d,
                  tol, problem.solid->Inside(p) ? ", inside" : "");
    throw InputError(key, msg);
  }
}

// [x, y, z], or surface coordinates on a solid whose type has them.
Vec3 ParsePoint(const nlohmann::json& j, const std::string& key,
                const Solid& solid) {
  if (j.contains(key) && j.at(key).is_object()) {
    return SolidSurfacePoint(solid, j.at(key), key);
  }
  return GetVec3(j, key, "");
}

std::string Directory(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

const char* FeasibilityName(Feasibility f) {
  return f == Feasibility::kOutside ? "outside" : "on_surface";
}

Problem ParseProblem(const nlohmann::json& j, const std::string& base_dir) {
  CheckKeys(j, "",
            {"name", "solid", "start", "goal", "waypoints", "feasibility"},
            {"options", "robot"});
  Problem problem;
  problem.name = GetString(j, "name", "");
  if (problem.name.empty()) throw InputError("name", "must not be empty");
  problem.solid = MakeSolid(j.at("solid"), "solid", base_dir);
  problem.start = ParsePoint(j, "start", *problem.solid);
  problem.goal = ParsePoint(j, "goal", *problem.solid);
  if (j.contains("robot")) problem.robot = ParseRobot(j.at("robot"), "robot");
  if (j.at("waypoints").is_string() &&
      j.at("waypoints").get<std::string>() == "auto") {
    // The fewest footsteps are counted in steps of step_max.
    if (!problem.robot) {
      throw InputError("waypoints", "\"auto\" needs a robot block");
    }
    const double segments = std::ceil((problem.goal - problem.start).norm() /
                                      problem.robot->step_max);
    if (!(segments + 1 <= 1000000)) {
      throw InputError("waypoints",
                       "\"auto\" needs more than 1000000 waypoints");
    }
    problem.auto_waypoints = true;
    problem.num_waypoints = std::max(3, static_cast<int>(segments) + 1);
  } else {
    const long long n = GetInteger(j, "waypoints", "");
    if (n < 3 || n > 1000000) {
      throw InputError("waypoints", "must be between 3 and 1000000, got " +
                                        std::to_string(n));
    }
    problem.num_waypoints = static_cast<int>(n);
  }
  const std::string feasibility = GetString(j, "feasibility", "");
  if (feasibility == "outside") {
    problem.feasibility = Feasibility::kOutside;
  } else if (feasibility == "on_surface") {
    problem.feasibility = Feasibility::kOnSurface;
  } else {
    throw InputError("feasibility", "unknown value '" + feasibility +
                                        "' (expected outside or on_surface)");
  }
  if (j.contains("options")) {
    const nlohmann::json& options = j.at("options");
    RequireObject(options, "options");
    for (auto it = options.begin(); it != options.end(); ++it) {
      if (!kSolverSections.count(it.key())) {
        throw InputError("options." + it.key(),
                         "unknown section (expected straight, nn_sa, ipopt, "
                         "ceres or search)");
      }
      RequireObject(it.value(), "options." + it.key());
      for (auto kv = it.value().begin(); kv != it.value().end(); ++kv) {
        const nlohmann::json& v = kv.value();
        if (!(v.is_string() || v.is_number() || v.is_boolean())) {
          throw InputError("options." + it.key() + "." + kv.key(),
                           "expected a string, number or boolean");
        }
      }
    }
    problem.options = options;
  }
  if ((problem.start - problem.goal).norm() <= 1e-12 * problem.Size()) {
    throw InputError("goal", "must differ from start");
  }
  CheckOnBoundary(problem, problem.start, "start");
  CheckOnBoundary(problem, problem.goal, "goal");
  return problem;
}

Problem LoadProblem(const std::string& path) {
  const nlohmann::json j = ReadJsonFile(path, "problem");
  Problem problem = ParseProblem(j, Directory(path));
  problem.source = path;
  return problem;
}

nlohmann::json ProblemToJson(const Problem& problem, bool as_quadrics) {
  nlohmann::json j;
  j["name"] = problem.name;
  j["solid"] = as_quadrics ? problem.solid->AsQuadricsJson()
                           : problem.solid->parameters();
  j["start"] = {problem.start[0], problem.start[1], problem.start[2]};
  j["goal"] = {problem.goal[0], problem.goal[1], problem.goal[2]};
  j["waypoints"] = problem.num_waypoints;
  j["feasibility"] = FeasibilityName(problem.feasibility);
  if (!problem.options.empty()) j["options"] = problem.options;
  if (problem.robot) j["robot"] = RobotToJson(*problem.robot);
  return j;
}

Path StraightLinePath(const Problem& problem) {
  const int n = problem.num_waypoints;
  Path path(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    path.row(i) = ((1.0 - s) * problem.start + s * problem.goal).transpose();
  }
  path.row(n - 1) = problem.goal.transpose();
  return path;
}

void PerpendicularPair(const Vec3& e, Vec3* u, Vec3* v) {
  int axis = 0;
  e.cwiseAbs().minCoeff(&axis);
  *u = e.cross(Vec3::Unit(axis)).normalized();
  *v = e.cross(*u);
}

}  // namespace bladepath
