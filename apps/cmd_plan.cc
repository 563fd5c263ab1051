// plan: a result's footprints as a footstep plan for a robot controller.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/cli_common.h"
#include "problems/json_fields.h"
#include "problems/parallel.h"
#include "problems/result_io.h"
#include "problems/robot_metrics.h"

namespace bladepath {
namespace {

// One row per footprint i. Feet alternate: footprint i is foot A's for even
// i, foot B's for odd i. Row 0 is foot A's first placement (step 0, length
// 0); row i >= 1 is step i: that foot moves to P_i, at step_length
// |P_i - P_{i-1}| from the other foot (the distance step_max limits).
std::string PlanCsv(const Problem& problem, const Path& path) {
  const Robot& robot = *problem.robot;
  const int rows = static_cast<int>(path.rows());
  // The foot margins cost most; each worker writes every K-th row.
  std::vector<std::string> lines(rows);
  RunWorkers(WorkersFor(rows), [&](int w, int workers) {
    char buf[512];
    for (int i = w; i < rows; i += workers) {
      const Vec3 p = path.row(i).transpose();
      const Vec3 n = OutwardNormal(*problem.solid, p);
      const double step = i == 0 ? 0.0 : (path.row(i) - path.row(i - 1)).norm();
      const double margin = robot.foot_tolerance -
                            FootDeviation(*problem.solid, p, robot.foot_radius);
      std::snprintf(buf, sizeof buf,
                    "%d,%c,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                    i, i % 2 == 0 ? 'A' : 'B', p.x(), p.y(), p.z(), n.x(),
                    n.y(), n.z(), step, margin);
      lines[i] = buf;
    }
  });
  std::string text =
      "step,foot,x,y,z,normal_x,normal_y,normal_z,step_length,foot_margin\n";
  for (const std::string& line : lines) text += line;
  return text;
}

}  // namespace

void AddPlanCommand(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "plan", "Write a result's footprints as a footstep plan (CSV)");
  struct Args {
    std::string result, csv, problem;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("result", args->result, "Result file of `bladepath solve`")
      ->required();
  cmd->add_option("--csv", args->csv, "Output CSV file (written atomically)")
      ->required();
  cmd->add_option("--problem", args->problem,
                  "Problem file (default: the result's robot.problem_file)");
  cmd->callback([args, exit_code] {
    const nlohmann::json j = ReadJsonFile(args->result, args->result);
    if (!j.is_object() || !j.contains("problem") || !j["problem"].is_string()) {
      throw InputError(args->result + ": problem", "missing problem name");
    }
    std::string problem_file = args->problem;
    if (problem_file.empty()) {
      const nlohmann::json* robot =
          j.contains("robot") && j["robot"].is_object() ? &j["robot"] : nullptr;
      if (robot == nullptr || !robot->contains("problem_file") ||
          !(*robot)["problem_file"].is_string()) {
        throw InputError(args->result + ": robot.problem_file",
                         "missing; give --problem");
      }
      problem_file = (*robot)["problem_file"].get<std::string>();
    }
    Problem problem = LoadProblem(problem_file);
    // "waypoints": "auto": the result holds the N that was found.
    if (problem.auto_waypoints && j.contains("waypoints") &&
        j["waypoints"].is_array() && j["waypoints"].size() >= 3) {
      problem.num_waypoints = static_cast<int>(j["waypoints"].size());
    }
    const std::string name = j["problem"].get<std::string>();
    if (name != problem.name) {
      throw InputError(
          args->result + ": problem",
          "'" + name + "' is not the problem '" + problem.name + "'");
    }
    if (!problem.robot) {
      throw InputError(problem_file + ": robot",
                       "missing; a plan needs the robot's foot");
    }
    const Path path = LoadInitialPath(args->result, problem, args->result);
    try {
      WriteFileAtomically(args->csv, PlanCsv(problem, path));
    } catch (const std::runtime_error& e) {
      throw InputError("--csv", e.what());
    }
    *exit_code = kExitOk;
  });
}

}  // namespace bladepath
