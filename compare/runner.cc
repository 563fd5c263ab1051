#include "compare/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#include "problems/result_io.h"
#include "problems/types.h"

namespace bladepath::compare {
namespace fs = std::filesystem;

namespace {

std::string RunFile(const std::string& dir, const PlannedRun& run) {
  return dir + "/runs/" + run.key + ".json";
}

bool ReadJson(const std::string& path, nlohmann::json* j) {
  std::ifstream in(path);
  if (!in) return false;
  try {
    *j = nlohmann::json::parse(in);
    return true;
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

// The children's environment: this one's, and where the user has not set
// BLADEPATH_THREADS, the cores shared among the jobs (at least one thread
// each), so that concurrent solves do not time each other's metrics.
std::vector<std::string> ChildEnvironment(int jobs) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) env.emplace_back(*e);
  if (jobs > 1 && std::getenv("BLADEPATH_THREADS") == nullptr) {
    const int cores = static_cast<int>(std::thread::hardware_concurrency());
    env.push_back("BLADEPATH_THREADS=" +
                  std::to_string(std::max(1, cores / jobs)));
  }
  return env;
}

pid_t Spawn(const RunnerOptions& options, const PlannedRun& run,
            const std::string& log, std::vector<std::string>* env) {
  std::vector<std::string> args = {options.bladepath_exe,
                                   "solve",
                                   run.problem_file,
                                   "--solver",
                                   run.solver.solver,
                                   "--out",
                                   RunFile(options.out_dir, run)};
  for (const auto& [k, v] : run.solver.set) {
    args.push_back("--set");
    args.push_back(k + "=" + v);
  }
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    std::vector<char*> argv, envp;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    for (std::string& e : *env) envp.push_back(e.data());
    envp.push_back(nullptr);
    execve(argv[0], argv.data(), envp.data());
    _exit(127);
  }
  if (pid < 0) throw std::runtime_error("fork failed");
  return pid;
}

// A run whose process died: record it so the table stays complete.
nlohmann::json CrashResult(const PlannedRun& run, int status,
                           const std::string& log) {
  std::ifstream in(log);
  std::string first;
  std::getline(in, first);
  std::string why = WIFSIGNALED(status)
                        ? "killed by signal " + std::to_string(WTERMSIG(status))
                        : "exit code " + std::to_string(WEXITSTATUS(status));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
      {"problem", run.problem},
      {"solver", run.solver.solver},
      {"status", "numerical_error"},
      {"energy", nan},
      {"length", nan},
      {"max_penetration", nan},
      {"max_surface_gap", nan},
      {"lower_bound", nullptr},
      {"gap", nullptr},
      {"iterations", -1},
      {"wall_time_ms", nan},
      {"waypoints", nlohmann::json::array()},
      {"options", run.solver.set},
      {"details", {{"error", "solve process failed: " + why + ": " + first}}}};
}

class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(isatty(2)) {}
  void Update(int done) {
    if (!tty_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_)
            .count();
    const double eta = done > 0 ? elapsed / done * (total_ - done) : 0.0;
    std::fprintf(stderr, "\r%d/%d runs, %.1f s elapsed, ~%.1f s left   ", done,
                 total_, elapsed, eta);
    if (done == total_) std::fprintf(stderr, "\n");
  }

 private:
  int total_;
  bool tty_;
  std::chrono::steady_clock::time_point start_ =
      std::chrono::steady_clock::now();
};

}  // namespace

std::vector<RunRecord> ExecuteRuns(const Suite& suite,
                                   const RunnerOptions& options) {
  const std::vector<PlannedRun> plan = PlanRuns(suite);
  fs::create_directories(options.out_dir + "/runs");
  fs::create_directories(options.out_dir + "/logs");
  nlohmann::json plan_json = {{"suite", suite.name},
                              {"runs", nlohmann::json::array()}};
  for (const PlannedRun& run : plan)
    plan_json["runs"].push_back(RunToJson(run));
  WriteFileAtomically(options.out_dir + "/plan.json", DumpJson(plan_json));

  std::vector<const PlannedRun*> mine;
  for (size_t i = 0; i < plan.size(); ++i) {
    if (static_cast<int>(i % options.shard_count) == options.shard_index - 1) {
      mine.push_back(&plan[i]);
    }
  }
  std::vector<const PlannedRun*> todo;
  for (const PlannedRun* run : mine) {
    nlohmann::json existing;
    if (options.resume && ReadJson(RunFile(options.out_dir, *run), &existing))
      continue;
    todo.push_back(run);
  }
  std::vector<std::string> env = ChildEnvironment(options.jobs);
  Progress progress(static_cast<int>(todo.size()));
  std::map<pid_t, const PlannedRun*> running;
  size_t next = 0;
  int done = 0;
  progress.Update(0);
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() &&
           static_cast<int>(running.size()) < options.jobs) {
      const PlannedRun* run = todo[next++];
      std::remove(RunFile(options.out_dir, *run).c_str());
      running[Spawn(options, *run,
                    options.out_dir + "/logs/" + run->key + ".log", &env)] =
          run;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) throw std::runtime_error("waitpid failed");
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const PlannedRun& run = *it->second;
    running.erase(it);
    const bool normal = WIFEXITED(status) &&
                        (WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 3);
    nlohmann::json result;
    if (!normal || !ReadJson(RunFile(options.out_dir, run), &result)) {
      const std::string log = options.out_dir + "/logs/" + run.key + ".log";
      WriteFileAtomically(RunFile(options.out_dir, run),
                          DumpJson(CrashResult(run, status, log)));
    }
    progress.Update(++done);
  }
  std::vector<RunRecord> records;
  for (const PlannedRun* run : mine) {
    RunRecord r{*run, {}};
    if (!ReadJson(RunFile(options.out_dir, *run), &r.result)) {
      throw std::runtime_error("run file missing after execution: " + run->key);
    }
    records.push_back(std::move(r));
  }
  return records;
}

std::vector<RunRecord> CollectRuns(const std::vector<std::string>& dirs,
                                   std::string* suite_name) {
  nlohmann::json plan;
  for (const std::string& dir : dirs) {
    nlohmann::json p;
    if (!ReadJson(dir + "/plan.json", &p)) {
      throw InputError(dir, "no plan.json (not a compare output directory)");
    }
    if (plan.is_null()) {
      plan = p;
    } else if (p != plan) {
      throw InputError(
          dir, "its plan differs from " + dirs[0] + "'s (another suite?)");
    }
  }
  *suite_name = plan["suite"];
  std::vector<RunRecord> records;
  for (const nlohmann::json& jr : plan["runs"]) {
    RunRecord r{RunFromJson(jr), {}};
    bool found = false;
    for (const std::string& dir : dirs) {
      if (ReadJson(RunFile(dir, r.run), &r.result)) {
        found = true;
        break;
      }
    }
    if (!found) {
      throw InputError(r.run.key,
                       "run " + r.run.problem + "/" + r.run.solver.label + "/" +
                           std::to_string(r.run.repeat) +
                           " is in no shard directory (unfinished shard?)");
    }
    records.push_back(std::move(r));
  }
  return records;
}

}  // namespace bladepath::compare
