// Google Benchmark of every backend, judged by the shared metrics: a run
// whose energy is more than the allowed relative gap above the reference
// optimum, or that penetrates by more than 1e-9 m, is reported as an error
// (with its gap, status and loops), not as a time. Reproduce with
//   build/compare/bench_solvers --benchmark_repetitions=5
//       --benchmark_report_aggregates_only=true
// Groups (filter with --benchmark_filter=REGEX):
//   parts/<solver>/<part>         each backend on each default part, default N
//   blades/<solver>/<problem>     IEA-15 paths (problems/blades/)
//   wrap/<solver>/<problem>       cambered segments against a cylinder
//                                 (problems/bench/README.md)
//   scaling/<solver>/<part>/N<n>  root cylinder and tip cone, N = 10 ... 10^4
//   bound/<problem>, bound_ipopt/<problem>
//                                 the proven bound of Ceres's, Ipopt's path
//   certify/<problem>             bladepath certify's branch and bound
//   flow/nn_sa_<flow>/root/N<n>   faithful against covariant NN/SA across N
//   flow_scaled_tol/...           the same with the tolerance scaled by
//   21/(N-1)
// Every entry reports iter_per_s: for nn_sa, the loop rate (loops per CPU
// second; Google Benchmark divides rates by CPU time).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "problems/certify/branch_bound.h"
#include "problems/certify/result_bound.h"
#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/registry.h"

#ifndef BLADEPATH_SOURCE_DIR
#define BLADEPATH_SOURCE_DIR "."
#endif

namespace bladepath {
namespace {

constexpr double kGap = kOptimumGap;
constexpr double kNnSaGap = kNearOptimumGap;
constexpr double kPenetration = 1e-9;  // metres
constexpr double kBladeGap = 1e-4;     // see the blades/ entries

using Settings = std::map<std::string, std::string>;

const Problem& CachedProblem(const std::string& file) {
  static std::map<std::string, std::unique_ptr<Problem>> cache;
  std::unique_ptr<Problem>& slot = cache[file];
  if (!slot) {
    slot = std::make_unique<Problem>(
        LoadProblem(std::string(BLADEPATH_SOURCE_DIR) + "/problems/" + file));
  }
  return *slot;
}

// The reference optimum: the closed form on cylinders, else the least
// feasible energy of the exact backends (computed once, outside the timing).
double Reference(const std::string& file) {
  static std::map<std::string, double> cache;
  const auto found = cache.find(file);
  if (found != cache.end()) return found->second;
  const Problem& p = CachedProblem(file);
  double best = std::numeric_limits<double>::infinity();
  if (!ClosedFormOptimalEnergy(p, &best)) {
    for (const char* name : {"ipopt", "ceres"}) {
      const std::unique_ptr<Solver> s = MakeSolver(name);
      const SolveResult r = s->Solve(p, BuildRequest(p, *s, {}));
      if (r.metrics.max_penetration <= kPenetration) {
        best = std::min(best, r.metrics.energy);
      }
    }
  }
  cache[file] = best;
  return best;
}

void Solve(benchmark::State& state, const std::string& solver_name,
           const std::string& file, const Settings& set, double allowed_gap) {
  const Problem& problem = CachedProblem(file);
  const std::unique_ptr<Solver> solver = MakeSolver(solver_name);
  const SolveRequest request = BuildRequest(problem, *solver, set);
  const double reference = Reference(file);
  SolveResult result;
  double loops = 0.0;
  for (auto _ : state) {
    result = solver->Solve(problem, request);
    benchmark::DoNotOptimize(result.waypoints.data());
    loops += result.iterations;
  }
  const double gap = (result.metrics.energy - reference) / reference;
  state.counters["rel_gap"] = gap;
  state.counters["penetration"] = result.metrics.max_penetration;
  state.counters["N"] = problem.num_waypoints;
  state.counters["iterations"] = result.iterations;
  // Per CPU second (Google Benchmark divides rates by CPU time).
  state.counters["iter_per_s"] =
      benchmark::Counter(loops, benchmark::Counter::kIsRate);
  state.SetLabel(StatusName(result.status));
  if (!(gap <= allowed_gap) ||
      !(result.metrics.max_penetration <= kPenetration)) {
    state.SkipWithError(
        ("not at the optimum: rel_gap " + std::to_string(gap) +
         ", penetration " + std::to_string(result.metrics.max_penetration) +
         ", status " + StatusName(result.status) + ", iterations " +
         std::to_string(result.iterations) + ", wall " +
         std::to_string(result.wall_time_ms) + " ms")
            .c_str());
  }
}

// A robot problem, timed by the solve's own clock (wall_time_ms: what the
// 100 ms target of docs/robot.md is about), not by the shared metrics that
// Solve computes after it (on the lofted blade about 1.5 s). A result that
// breaks a limit of the problem or its robot is an error.
void RobotSolve(benchmark::State& state, const std::string& solver_name,
                const std::string& file) {
  const Problem& problem = CachedProblem(file);
  const std::unique_ptr<Solver> solver = MakeSolver(solver_name);
  const SolveRequest request = BuildRequest(problem, *solver, {});
  SolveResult result;
  for (auto _ : state) {
    result = solver->Solve(problem, request);
    state.SetIterationTime(result.wall_time_ms * 1e-3);
  }
  state.counters["energy"] = result.metrics.energy;
  state.counters["steps"] =
      result.metrics.robot ? result.metrics.robot->steps : 0;
  state.SetLabel(StatusName(result.status));
  const std::string violation = ConstraintViolation(problem, result.metrics);
  if (!violation.empty()) state.SkipWithError(violation.c_str());
}

// The proven lower bound every result carries (problems/certify/
// result_bound.h), alone, on one solver's path: Solve includes it after its
// clock.
void Bound(benchmark::State& state, const std::string& solver_name,
           const std::string& file) {
  const Problem& problem = CachedProblem(file);
  const std::unique_ptr<Solver> solver = MakeSolver(solver_name);
  const SolveResult solved =
      solver->Solve(problem, BuildRequest(problem, *solver, {}));
  double lower_bound = 0.0;
  long nodes = 0;
  std::string method;
  for (auto _ : state) {
    const certify::ResultBound bound =
        certify::BoundFromPath(problem, solved.waypoints);
    lower_bound = bound.lower_bound;
    nodes = bound.nodes;
    method = bound.method;
    benchmark::DoNotOptimize(lower_bound);
  }
  state.counters["gap"] =
      (solved.metrics.energy - lower_bound) / solved.metrics.energy;
  state.counters["nodes"] = static_cast<double>(nodes);
  state.SetLabel(method);
}

// What `bladepath certify`'s wall_time_ms times: the branch and bound with
// its own incumbent, at the command's defaults (tol 1e-6), without the
// certificate's JSON; a run that does not certify is an error.
void CertifyRun(benchmark::State& state, const std::string& file) {
  const Problem& problem = CachedProblem(file);
  certify::BranchBoundOptions options;
  options.max_time_s = 10.0;
  certify::BranchBoundResult result;
  for (auto _ : state) {
    result = certify::BranchAndBound(problem, options);
    // Not on a double member: this Google Benchmark's DoNotOptimize
    // clobbers one (the gap came out wrong).
    benchmark::DoNotOptimize(result.nodes);
  }
  state.counters["gap"] =
      (result.upper_bound - result.lower_bound) / result.upper_bound;
  state.counters["nodes"] = static_cast<double>(result.nodes);
  state.counters["newton_steps"] = static_cast<double>(result.newton_steps);
  state.SetLabel(certify::CertifyStatusName(result.status));
  if (result.status != certify::CertifyStatus::kCertified) {
    state.SkipWithError(("not certified: " + result.reason).c_str());
  }
}

benchmark::internal::Benchmark* Register(const std::string& name,
                                         const std::string& solver,
                                         const std::string& file,
                                         const Settings& set, double gap) {
  return benchmark::RegisterBenchmark(name.c_str(), Solve, solver, file, set,
                                      gap)
      ->Unit(benchmark::kMillisecond);
}

const Settings kCovariant = {{"nn_sa.reading", "covariant"}};

void RegisterAll() {
  const std::vector<std::string> solvers = SolverNames();
  for (const char* part : {"root", "middle", "tip"}) {
    const std::string file = std::string(part) + ".json";
    for (const std::string& s : solvers) {
      if (s == "straight") continue;  // not an optimiser
      Register("parts/" + s + "/" + part, s, file, {},
               s == "nn_sa" ? kNnSaGap : kGap);
    }
    Register("parts/nn_sa_covariant/" + std::string(part), "nn_sa", file,
             kCovariant, kNnSaGap);
  }
  // Each local solver alone, from the straight start (search.strategy=none).
  for (const char* part : {"root", "middle", "tip"}) {
    const std::string file = std::string(part) + ".json";
    for (const std::string s : {"ipopt", "ceres"}) {
      Register("parts/" + s + "_alone/" + part, s, file,
               {{"search.strategy", "none"}}, kGap);
    }
  }
  // The shared searches' share of the time (docs/cut_search.md).
  for (const char* part : {"root", "middle", "tip"}) {
    const std::string file = std::string(part) + ".json";
    for (const std::string s : {"ipopt", "ceres"}) {
      Register(
          "parts/" + s + "_no_search/" + part, s, file,
          {{"search.cut_search", "false"}, {"search.discrete_start", "false"}},
          kGap);
    }
  }
  // tiny (docs/tiny.md): its local solver alone on each part, on the bench
  // cylinder, and the cylinder and cone at N = 10 and 100 (its dense solve
  // refuses N > 200).
  for (const char* part : {"root", "middle", "tip"}) {
    Register("parts/tiny_alone/" + std::string(part), "tiny",
             std::string(part) + ".json", {{"search.strategy", "none"}}, kGap);
  }
  Register("wrap/tiny/cylinder-N25", "tiny", "bench/cylinder-N25.json", {},
           kGap);
  Register("wrap/tiny_alone/cylinder-N25", "tiny", "bench/cylinder-N25.json",
           {{"search.strategy", "none"}}, kGap);
  for (const char* part : {"root", "tip"}) {
    for (int n : {10, 100}) {
      const std::string tail = std::string(part) + "/N" + std::to_string(n);
      Register(
          "scaling/tiny/" + tail, "tiny",
          "extra/" + std::string(part) + "-N" + std::to_string(n) + ".json", {},
          kGap);
    }
  }
  Register("parts/nn_sa_rk4_stability_alpha0.3/middle", "nn_sa", "middle.json",
           {{"nn_sa.reading", "rk4-stability"}, {"nn_sa.alpha", "0.3"}},
           kNnSaGap);
  // Real blades (issue 16): IEA-15's root-to-tip path at N = 400 on the
  // surface, and a path round its trailing edge. The bound on the gap is
  // looser than kGap: the root-to-tip path has several local optima close
  // together, and the two backends end in different ones
  // (results/blades/README.md gives the gap).
  for (const char* problem : {"root-to-tip", "round-trailing-edge"}) {
    for (const std::string s : {"ipopt", "ceres"}) {
      Register("blades/" + s + "/" + problem, s,
               "blades/" + std::string(problem) + ".json", {}, kBladeGap);
    }
  }
  // The robot on IEA-15 from root to tip (docs/robot.md), Ipopt and Ceres.
  for (const std::string s : {"ipopt", "ceres"}) {
    benchmark::RegisterBenchmark(("robot/" + s + "/iea15-root-to-tip").c_str(),
                                 RobotSolve, s, "robot/iea15-root-to-tip.json")
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond);
  }
  // Issue 15's wrap-round target: cambered segments of about 30 waypoints
  // against a 25-waypoint cylinder (problems/bench/README.md); the local
  // solver alone on the cylinder is the plain NLP the strategy is measured
  // against.
  for (const std::string s : {"ipopt", "ceres"}) {
    Register("wrap/" + s + "/cylinder-N25", s, "bench/cylinder-N25.json", {},
             kGap);
    Register("wrap/" + s + "_alone/cylinder-N25", s, "bench/cylinder-N25.json",
             {{"search.strategy", "none"}}, kGap);
  }
  for (const std::string s : {"ipopt", "ceres", "tiny"}) {
    for (int k : {0, 2, 4, 5, 9, 13, 18}) {
      const std::string name = "cambered-s7-" + std::to_string(k) + "-N30";
      Register("wrap/" + s + "/" + name, s, "bench/" + name + ".json", {},
               kGap);
    }
  }
  // The branch and bound as the search, on the same problems.
  for (const std::string s : {"ipopt", "ceres"}) {
    for (const std::string name :
         {"cylinder-N25", "cambered-s7-0-N30", "cambered-s7-2-N30",
          "cambered-s7-4-N30", "cambered-s7-5-N30", "cambered-s7-9-N30",
          "cambered-s7-13-N30", "cambered-s7-18-N30"}) {
      Register("global/" + s + "/" + name, s, "bench/" + name + ".json",
               {{"search.strategy", "global"}}, kGap);
    }
  }
  for (const std::string file :
       {"bench/cylinder-N25.json", "middle.json", "root.json", "tip.json",
        "bench/cambered-s7-13-N30.json"}) {
    benchmark::RegisterBenchmark(("bound/" + file).c_str(), Bound, "ceres",
                                 file)
        ->Unit(benchmark::kMillisecond);
  }
  for (const std::string file : {"root.json", "middle.json", "tip.json"}) {
    benchmark::RegisterBenchmark(("bound_ipopt/" + file).c_str(), Bound,
                                 "ipopt", file)
        ->Unit(benchmark::kMillisecond);
  }
  // The certify targets (docs/certify/speed.md): the middle part and each
  // cambered bench section.
  for (const std::string file :
       {"middle.json", "bench/cambered-s7-0-N30.json",
        "bench/cambered-s7-2-N30.json", "bench/cambered-s7-4-N30.json",
        "bench/cambered-s7-5-N30.json", "bench/cambered-s7-9-N30.json",
        "bench/cambered-s7-13-N30.json", "bench/cambered-s7-18-N30.json"}) {
    benchmark::RegisterBenchmark(("certify/" + file).c_str(), CertifyRun, file)
        ->Unit(benchmark::kMillisecond);
  }
  for (const char* part : {"root", "tip"}) {
    for (int n : {10, 100, 1000, 10000}) {
      const std::string file =
          "extra/" + std::string(part) + "-N" + std::to_string(n) + ".json";
      const std::string tail = std::string(part) + "/N" + std::to_string(n);
      Register("scaling/ipopt/" + tail, "ipopt", file, {}, kGap);
      Register("scaling/ceres/" + tail, "ceres", file, {}, kGap);
      if (std::string(part) == "root" && n <= 1000) {
        // The baseline started from the straight line.
        Register("scaling/ipopt_init_straight/" + tail, "ipopt", file,
                 {{"ipopt.init", "straight"}}, kGap);
      }
    }
  }
  // Faithful against covariant NN/SA across N on the root cylinder, by the
  // paper's rule (|dE| < 1e-5) and by that rule scaled with E's size
  // (E* ~ 1/(N-1)): 1e-5 * 21 / (N - 1). The large N are long solves, so
  // one iteration each, and at N = 10^4 one repetition
  // (docs/performance.md).
  for (int n : {22, 100, 1000, 10000}) {
    const std::string file =
        n == 22 ? "root.json" : "extra/root-N" + std::to_string(n) + ".json";
    const std::string tail = "root/N" + std::to_string(n);
    char tol[32];
    std::snprintf(tol, sizeof tol, "%.3g", 1e-5 * 21.0 / (n - 1));
    for (const bool scaled : {false, true}) {
      if (scaled && n == 22) continue;     // the same as the paper's rule
      if (scaled && n == 10000) continue;  // both flows: minutes per solve
      const std::string group = scaled ? "flow_scaled_tol/" : "flow/";
      for (const bool covariant : {false, true}) {
        Settings set = covariant ? kCovariant : Settings{};
        if (scaled) set["tolerance"] = tol;
        benchmark::internal::Benchmark* b = Register(
            group + (covariant ? "nn_sa_covariant/" : "nn_sa_faithful/") + tail,
            "nn_sa", file, set, kNnSaGap);
        if (n >= 1000) b->Iterations(1);
        if (n >= 10000) b->Repetitions(1);
      }
    }
  }
}

}  // namespace
}  // namespace bladepath

int main(int argc, char** argv) {
  bladepath::RegisterAll();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
