// compare and merge: suites of runs, tables and reports.
#include <unistd.h>

#include <array>
#include <climits>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "apps/cli_common.h"
#include "compare/figures.h"
#include "compare/runner.h"
#include "compare/tables.h"
#include "problems/result_io.h"
#include "problems/types.h"

namespace bladepath {
namespace {

std::string SelfExe() {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the bladepath executable");
  buf[n] = '\0';
  return buf;
}

void ParseShard(const std::string& text, int* k, int* n) {
  if (text.empty()) return;
  if (std::sscanf(text.c_str(), "%d/%d", k, n) != 2 || *n < 1 || *k < 1 ||
      *k > *n || text.find('/') == std::string::npos) {
    throw InputError("--shard",
                     "expected K/N with 1 <= K <= N, got '" + text + "'");
  }
}

}  // namespace

void AddCompareCommands(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand(
      "compare",
      "Run a suite of problems x solvers x repeats; write tables and a report");
  struct Args {
    std::string suite, out, shard;
    int jobs = 1;
    bool resume = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("suite", args->suite, "Suite file (JSON)")->required();
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_option("--jobs", args->jobs, "Solve processes at once")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--shard", args->shard, "Run only shard K of N (K/N)");
  cmd->add_flag("--resume", args->resume, "Keep finished runs in --out");
  cmd->callback([args, exit_code] {
    compare::RunnerOptions options;
    ParseShard(args->shard, &options.shard_index, &options.shard_count);
    const compare::Suite suite = compare::LoadSuite(args->suite);
    for (const auto& [run, why] : suite.refused) {
      std::fprintf(stderr, "compare: not run: %s on %s (%s)\n",
                   run.second.c_str(), suite.problem_names[run.first].c_str(),
                   why.c_str());
    }
    options.out_dir = args->out;
    options.jobs = args->jobs;
    options.resume = args->resume;
    options.bladepath_exe = SelfExe();
    const std::vector<compare::RunRecord> records =
        compare::ExecuteRuns(suite, options);
    compare::WriteTables(args->out, suite.name, records, args->jobs);
    std::printf("%s", compare::ReportMarkdown(suite.name, records).c_str());
    *exit_code = kExitOk;
  });

  CLI::App* merge = app.add_subcommand(
      "merge", "Merge shard directories of one suite into one set of tables");
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  merge->add_option("dirs", *dirs, "Shard output directories")->required();
  merge->add_option("--out", *out, "Output directory")->required();
  merge->callback([dirs, out, exit_code] {
    std::string suite_name;
    const std::vector<compare::RunRecord> records =
        compare::CollectRuns(*dirs, &suite_name);
    std::filesystem::create_directories(*out);
    compare::WriteTables(*out, suite_name, records, 0);
    *exit_code = kExitOk;
  });
}

}  // namespace bladepath

namespace bladepath {

void AddFiguresCommand(CLI::App& app, int* exit_code) {
  CLI::App* cmd = app.add_subcommand("figures",
                                     "Plot a compare output directory: paths "
                                     "per problem, performance profile");
  auto dir = std::make_shared<std::string>();
  cmd->add_option("dir", *dir, "Output directory of compare or merge")
      ->required();
  cmd->callback([dir, exit_code] {
    std::string suite_name;
    const std::vector<compare::RunRecord> records =
        compare::CollectRuns({*dir}, &suite_name);
    std::map<std::string, std::vector<compare::LabelledPath>> paths;
    std::map<std::string, std::string> files;
    for (const compare::RunRecord& r : records) {
      if (r.run.repeat != 0) continue;
      const nlohmann::json& w = r.result["waypoints"];
      if (!w.is_array() || w.empty()) continue;
      // A run that failed numerically has non-finite waypoints (null in
      // JSON): it has no path to draw.
      Path p(w.size(), 3);
      bool finite = true;
      for (size_t i = 0; i < w.size() && finite; ++i) {
        for (int k = 0; k < 3 && finite; ++k) {
          finite = w[i].is_array() && w[i].size() == 3 && w[i][k].is_number();
          if (finite) p(i, k) = w[i][k].get<double>();
        }
      }
      if (!finite) continue;
      paths[r.run.problem].push_back({r.run.solver.label, p});
      files[r.run.problem] = r.run.problem_file;
    }
    std::filesystem::create_directories(*dir + "/figures");
    for (const auto& [problem, list] : paths) {
      const Problem loaded = LoadProblem(files[problem]);
      compare::PlotPaths(loaded, list,
                         *dir + "/figures/paths-" + problem + ".png");
      if (loaded.solid->type() == "windio_blade") {
        compare::PlotUnwrapped(loaded, list,
                               *dir + "/figures/unwrapped-" + problem + ".png");
      }
    }
    compare::PlotProfile(*dir + "/time_profile.csv",
                         *dir + "/figures/profile.png");
    *exit_code = kExitOk;
  });
}

}  // namespace bladepath

namespace bladepath {

void AddPlotCommands(CLI::App& app, int* exit_code) {
  CLI::App* sweep = app.add_subcommand(
      "plot-alpha-sweep", "Plot an nn-sa-alpha-sweep CSV (Figure 9 analogue)");
  struct SweepArgs {
    std::string csv, out, title;
    double paper_alpha = 0.5;
  };
  auto s = std::make_shared<SweepArgs>();
  sweep->add_option("csv", s->csv, "alpha_sweep_<part>.csv")->required();
  sweep->add_option("--out", s->out, "PNG file")->required();
  sweep->add_option("--title", s->title, "Plot title");
  sweep->add_option("--paper-alpha", s->paper_alpha,
                    "The paper's alpha for this part");
  sweep->callback([s, exit_code] {
    compare::PlotAlphaSweep(s->csv, s->title.empty() ? s->csv : s->title,
                            s->paper_alpha, s->out);
    *exit_code = kExitOk;
  });
  CLI::App* trace = app.add_subcommand(
      "plot-trace",
      "Plot the paths recorded in an nn_sa trace CSV (Figure 7 analogue)");
  auto t = std::make_shared<std::array<std::string, 3>>();
  trace->add_option("problem", (*t)[0], "Problem file")->required();
  trace->add_option("trace", (*t)[1], "Trace CSV (nn_sa.trace=FILE)")
      ->required();
  trace->add_option("--out", (*t)[2], "PNG file")->required();
  trace->callback([t, exit_code] {
    compare::PlotTraceSnapshots(LoadProblem((*t)[0]), (*t)[1], (*t)[2]);
    *exit_code = kExitOk;
  });
  CLI::App* paths = app.add_subcommand(
      "plot-paths",
      "Plot result files of one problem as `figures` does: "
      "DIR/paths-<problem>.png and, on a blade, DIR/unwrapped-<problem>.png");
  struct PathsArgs {
    std::string problem, out;
    std::vector<std::string> results;
  };
  auto a = std::make_shared<PathsArgs>();
  paths->add_option("problem", a->problem, "Problem file")->required();
  paths->add_option("results", a->results, "Result JSON files (solve --out)")
      ->required();
  paths->add_option("--out-dir", a->out, "Directory of the PNG files")
      ->required();
  paths->callback([a, exit_code] {
    const Problem problem = LoadProblem(a->problem);
    std::vector<compare::LabelledPath> list;
    for (const std::string& file : a->results) {
      // The waypoints are read and checked before anything is drawn.
      const Path p = LoadInitialPath(file, problem, file);
      const nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
      const bool named = j.contains("solver") && j["solver"].is_string();
      list.push_back({named ? j["solver"].get<std::string>() : file, p});
    }
    std::filesystem::create_directories(a->out);
    compare::PlotPaths(problem, list,
                       a->out + "/paths-" + problem.name + ".png");
    if (problem.solid->type() == "windio_blade") {
      compare::PlotUnwrapped(problem, list,
                             a->out + "/unwrapped-" + problem.name + ".png");
    }
    *exit_code = kExitOk;
  });
}

}  // namespace bladepath
