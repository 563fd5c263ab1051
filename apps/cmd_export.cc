// export: a problem's solid and result paths for ParaView.
#include <memory>

#include "apps/cli_common.h"
#include "compare/vtk_export.h"
#include "problems/json_fields.h"
#include "problems/result_io.h"

namespace bladepath {

void AddExportCommand(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a problem's surface and result paths as VTK PolyData");
  struct Args {
    std::string problem, vtk;
    std::vector<std::string> results;
    int cells = 64;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("problem", args->problem, "Problem file (JSON)")->required();
  cmd->add_option("results", args->results,
                  "Result files of `bladepath solve` on that problem");
  cmd->add_option("--vtk", args->vtk, "Output .vtp file (VTK XML PolyData)")
      ->required();
  cmd->add_option("--cells", args->cells,
                  "Tessellation cells per axis of the bounding box");
  cmd->callback([args, exit_code] {
    const Problem problem = LoadProblem(args->problem);
    std::vector<compare::LabelledPath> paths;
    for (const std::string& file : args->results) {
      const nlohmann::json j = ReadJsonFile(file, file);
      if (!j.is_object() || !j.contains("problem") ||
          !j["problem"].is_string()) {
        throw InputError(file + ": problem", "missing problem name");
      }
      const std::string name = j["problem"].get<std::string>();
      if (name != problem.name) {
        throw InputError(
            file + ": problem",
            "'" + name + "' is not the problem '" + problem.name + "'");
      }
      const bool named = j.contains("solver") && j["solver"].is_string();
      paths.push_back({named ? j["solver"].get<std::string>() : file,
                       LoadInitialPath(file, problem, file)});
    }
    const compare::SurfaceMesh mesh =
        compare::TessellateBoundary(*problem.solid, args->cells);
    WriteFileAtomically(args->vtk, compare::PolyDataXml(mesh, paths));
    *exit_code = kExitOk;
  });
}

}  // namespace bladepath
