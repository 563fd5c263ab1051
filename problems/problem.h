#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "problems/robot.h"
#include "problems/solid.h"

namespace bladepath {

enum class Feasibility { kOutside, kOnSurface };
const char* FeasibilityName(Feasibility f);

struct Problem {
  std::string name;
  std::shared_ptr<const Solid> solid;
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  int num_waypoints = 0;  // N, start and goal included
  // `"waypoints": "auto"` (needs a robot): the fewest footsteps, found by
  // solvers/auto_waypoints.h; num_waypoints is then the first N it tries.
  bool auto_waypoints = false;
  Feasibility feasibility = Feasibility::kOutside;
  std::optional<Robot> robot;  // the `robot` block; absent = the seed's model
  // Per-solver settings from the file: {"nn_sa": {...}, "ipopt": {...}, ...}.
  nlohmann::json options = nlohmann::json::object();
  std::string source;  // the file it came from, if any

  // Bounding-box diagonal: the part's size.
  double Size() const { return solid->bounding_box().Diagonal(); }
};

// Parses and validates; throws InputError naming the field on any fault.
// Files the solid names are relative to `base_dir` (the problem file's
// directory). Start and goal are [x, y, z] or, on a solid whose type has
// them, surface coordinates (windio_blade: {"s", "side", "x_c"}; see
// problems/solid_registry.h).
Problem ParseProblem(const nlohmann::json& j, const std::string& base_dir = "");
Problem LoadProblem(const std::string& path);
nlohmann::json ProblemToJson(const Problem& problem, bool as_quadrics = false);

// The seed's initial path (eq. 15): N points evenly spaced from start to goal.
Path StraightLinePath(const Problem& problem);

// u, v with (e, u, v) orthonormal, for a unit vector e (the chord's
// direction): u = e x the coordinate axis e is least along, v = e x u.
void PerpendicularPair(const Vec3& e, Vec3* u, Vec3* v);

// Waypoints with fixed ends: counts from 0 to N-1.
inline int NumFree(const Problem& problem) { return problem.num_waypoints - 2; }

}  // namespace bladepath
