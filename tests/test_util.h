#pragma once

#include <cstdlib>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "problems/problem.h"
#include "solvers/registry.h"
#include "tests/test_paths.h"

namespace bladepath::testing {

// The size of a long sweep (tests/*_long_test.cc): `full`, or at most the
// environment variable BLADEPATH_LONG_SAMPLE if it is set (a bounded sample,
// the first cases of the same fixed-seed sequence).
inline int LongSample(int full) {
  const char* env = std::getenv("BLADEPATH_LONG_SAMPLE");
  if (env == nullptr || *env == '\0') return full;
  const int n = std::atoi(env);
  return n > 0 && n < full ? n : full;
}

inline std::string SourcePath(const std::string& rel) {
  return std::string(BLADEPATH_SOURCE_DIR) + "/" + rel;
}

// A cylinder problem from (R, 0, z0) to angle dtheta, height z0 + dz.
inline nlohmann::json CylinderProblemJson(
    double radius, double dtheta, double dz, int waypoints,
    const std::string& feasibility = "outside") {
  const double z0 = 0.5;
  return {
      {"name", "cylinder-test"},
      {"solid",
       {{"type", "cylinder"},
        {"radius", radius},
        {"z_min", 0.0},
        {"z_max", z0 + std::abs(dz) + 1.0}}},
      {"start", {radius, 0.0, z0}},
      {"goal", {radius * std::cos(dtheta), radius * std::sin(dtheta), z0 + dz}},
      {"waypoints", waypoints},
      {"feasibility", feasibility}};
}

// problems/<name>.json with its feasibility mode set ("outside" or
// "on_surface").
inline Problem LoadPart(const std::string& name,
                        const std::string& feasibility) {
  Problem p = LoadProblem(SourcePath("problems/" + name + ".json"));
  p.feasibility = feasibility == "outside" ? Feasibility::kOutside
                                           : Feasibility::kOnSurface;
  return p;
}

// (value - reference) / reference.
inline double RelativeError(double value, double reference) {
  return (value - reference) / reference;
}

// One solve through the registry, as the command line runs it.
inline SolveResult SolveWith(const std::string& solver_name,
                             const Problem& problem,
                             const std::map<std::string, std::string>& set = {},
                             const std::optional<Path>& init = std::nullopt) {
  const std::unique_ptr<Solver> solver = MakeSolver(solver_name);
  SolveRequest request = BuildRequest(problem, *solver, set);
  request.initial_path = init;
  return solver->Solve(problem, request);
}

// Returns a fixed path and status, as a solver that trusts its own flag would.
class StubSolver final : public Solver {
 public:
  StubSolver(Path path, SolveStatus status, Capabilities capabilities = {})
      : path_(std::move(path)),
        status_(status),
        capabilities_(std::move(capabilities)) {}
  std::string name() const override { return "stub"; }
  std::vector<OptionSpec> option_specs() const override { return {}; }
  Capabilities capabilities() const override { return capabilities_; }
  mutable int calls = 0;

 private:
  SolveResult DoSolve(const Problem&, const SolveRequest&) const override {
    ++calls;
    SolveResult r;
    r.status = status_;
    r.waypoints = path_;
    return r;
  }
  Path path_;
  SolveStatus status_;
  Capabilities capabilities_;
};

}  // namespace bladepath::testing
