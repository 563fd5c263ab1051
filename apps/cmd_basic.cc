// describe, solve and demo.
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/cli_common.h"
#include "problems/blade/blade_curvature.h"
#include "problems/result_io.h"
#include "solvers/auto_waypoints.h"
#include "solvers/registry.h"

namespace bladepath {

void AddDescribeCommand(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "describe", "Print a problem's faces, curvature ranges and bounding box");
  auto file = std::make_shared<std::string>();
  auto as_quadrics = std::make_shared<bool>(false);
  cmd->add_option("problem", *file, "Problem file (JSON)")->required();
  cmd->add_flag("--as-quadrics", *as_quadrics,
                "Also print the problem with its solid written as quadrics");
  cmd->callback([file, as_quadrics, exit_code] {
    const Problem problem = LoadProblem(*file);
    const Solid& solid = *problem.solid;
    nlohmann::json j;
    j["name"] = problem.name;
    j["type"] = solid.type();
    j["M"] = solid.num_faces();
    nlohmann::json faces = nlohmann::json::array();
    for (int m = 0; m < solid.num_faces(); ++m) {
      const CurvatureRange& k = solid.FaceCurvatureRange(m);
      nlohmann::json face = {{"name", solid.face(m).name()},
                             {"k_min", k.k_min},
                             {"k_max", k.k_max},
                             {"samples", k.samples}};
      // Where each extreme lies: surface coordinates on a blade's loft.
      const auto* loft = dynamic_cast<const BladeLoftFace*>(&solid.face(m));
      if (loft != nullptr && k.samples > 0) {
        for (const auto& [key, p] : {std::pair{"k_min_at", k.at_min},
                                     std::pair{"k_max_at", k.at_max}}) {
          const CurvatureExtreme e = SurfaceCoordinatesOf(*loft, p);
          face[key] = {{"s", e.s}, {"x_c", e.x_c}, {"side", e.side}};
        }
      }
      faces.push_back(face);
    }
    j["faces"] = faces;
    const BoundingBox& box = solid.bounding_box();
    j["bounding_box"] = {{"min", {box.min[0], box.min[1], box.min[2]}},
                         {"max", {box.max[0], box.max[1], box.max[2]}},
                         {"diagonal", box.Diagonal()}};
    // Resolved points (start and goal may be given as surface coordinates).
    j["start"] = {problem.start[0], problem.start[1], problem.start[2]};
    j["goal"] = {problem.goal[0], problem.goal[1], problem.goal[2]};
    j["start_distance"] = solid.BoundaryDistance(problem.start);
    j["goal_distance"] = solid.BoundaryDistance(problem.goal);
    j["waypoints"] = problem.num_waypoints;
    j["feasibility"] = FeasibilityName(problem.feasibility);
    if (*as_quadrics) j["problem"] = ProblemToJson(problem, true);
    std::cout << DumpJson(j);
    *exit_code = kExitOk;
  });
}

void AddSolveCommand(CLI::App& app, int* exit_code) {
  CLI::App* cmd =
      app.add_subcommand("solve", "Solve a problem with one solver");
  struct Args {
    std::string file, solver, out, init;
    std::vector<std::string> set;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("problem", args->file, "Problem file (JSON)")->required();
  cmd->add_option("--solver", args->solver, "Solver name")->required();
  cmd->add_option("--out", args->out,
                  "Write the result JSON here (atomically)");
  cmd->add_option("--init", args->init, "Warm start from a result JSON");
  cmd->add_option("--set", args->set, "KEY=VALUE option (repeatable)");
  cmd->callback([args, exit_code] {
    Problem problem = LoadProblem(args->file);
    const std::unique_ptr<Solver> solver = MakeSolver(args->solver);
    SolveRequest request =
        BuildRequest(problem, *solver, ParseSetPairs(args->set));
    if (!args->init.empty())
      request.initial_path = LoadInitialPath(args->init, problem);
    const SolveResult result = SolveDispatch(*solver, &problem, request);
    const std::string text = DumpJson(WithAutoWaypoints(
        result, ResultToJson(problem, solver->name(), result)));
    if (args->out.empty()) {
      std::cout << text << std::flush;
    } else {
      WriteFileAtomically(args->out, text);
    }
    *exit_code = IsSuccess(result.status) ? kExitOk : kExitUnsuccessful;
  });
}

void AddDemoCommand(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "demo", "Solve problem files with every solver and print a table");
  auto files = std::make_shared<std::vector<std::string>>();
  cmd->add_option("problems", *files, "Problem files")->required();
  cmd->callback([files, exit_code] {
    std::vector<Problem> problems;
    for (const std::string& f : *files) problems.push_back(LoadProblem(f));
    std::printf(
        "| problem | solver | status | energy | length | max_penetration | "
        "max_surface_gap | iterations | wall_time_ms |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|\n");
    for (const Problem& problem : problems) {
      for (const std::string& name : SolverNames()) {
        const std::unique_ptr<Solver> solver = MakeSolver(name);
        const SolveResult r =
            solver->Solve(problem, BuildRequest(problem, *solver, {}));
        std::printf(
            "| %s | %s | %s | %.17g | %.17g | %.3g | %.3g | %d | %.3f |\n",
            problem.name.c_str(), name.c_str(), StatusName(r.status),
            r.metrics.energy, r.metrics.length, r.metrics.max_penetration,
            r.metrics.max_surface_gap, r.iterations, r.wall_time_ms);
      }
    }
    *exit_code = kExitOk;
  });
}

}  // namespace bladepath
