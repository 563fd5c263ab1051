#include "solvers/registry.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

#include "nn_sa/nn_sa_solver.h"
#include "problems/json_fields.h"
#include "solvers/search/global_strategy.h"
#include "solvers/search/moves.h"
#include "solvers/search/options.h"

namespace bladepath {
namespace {

struct Entry {
  const char* name;
  std::unique_ptr<Solver> (*make)();
};

// One line per backend.
const Entry kSolvers[] = {
    {"ceres", MakeCeresSolver},       {"ceres_energy", MakeCeresEnergySolver},
    {"ipopt", MakeIpoptSolver},       {"nn_sa", MakeNnSaSolver},
    {"straight", MakeStraightSolver}, {"tiny", MakeTinySolver},
};

class FunctionSolver final : public Solver {
 public:
  FunctionSolver(std::string name, OptionSpecsFn specs, SolveFn solve,
                 Capabilities capabilities)
      : name_(std::move(name)),
        specs_(specs),
        solve_(solve),
        capabilities_(std::move(capabilities)) {}
  std::string name() const override { return name_; }
  std::vector<OptionSpec> option_specs() const override { return specs_(); }
  Capabilities capabilities() const override { return capabilities_; }

 private:
  SolveResult DoSolve(const Problem& problem,
                      const SolveRequest& request) const override {
    return solve_(problem, request);
  }
  std::string name_;
  OptionSpecsFn specs_;
  SolveFn solve_;
  Capabilities capabilities_;
};

std::string RawString(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace

std::unique_ptr<Solver> MakeFunctionSolver(std::string name,
                                           OptionSpecsFn option_specs,
                                           SolveFn solve,
                                           Capabilities capabilities) {
  return std::make_unique<FunctionSolver>(std::move(name), option_specs, solve,
                                          std::move(capabilities));
}

std::vector<std::string> SolverNames() {
  std::vector<std::string> names;
  for (const Entry& e : kSolvers) names.push_back(e.name);
  std::sort(names.begin(), names.end());
  return names;
}

std::unique_ptr<Solver> MakeSolver(const std::string& name) {
  for (const Entry& e : kSolvers) {
    if (name != e.name) continue;
    std::unique_ptr<Solver> solver = e.make();
    const std::vector<OptionSpec> specs = solver->option_specs();
    const bool searches = std::any_of(
        specs.begin(), specs.end(),
        [](const OptionSpec& spec) { return spec.key == "search.strategy"; });
    return searches ? search::WithGlobalStrategy(std::move(solver))
                    : std::move(solver);
  }
  std::string known;
  for (const std::string& n : SolverNames())
    known += (known.empty() ? "" : ", ") + n;
  throw InputError("solver",
                   "unknown solver '" + name + "' (available: " + known + ")");
}

std::map<std::string, std::string> ParseSetPairs(
    const std::vector<std::string>& pairs) {
  std::map<std::string, std::string> out;
  for (const std::string& pair : pairs) {
    const size_t eq = pair.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set", "expected KEY=VALUE, got '" + pair + "'");
    }
    out[pair.substr(0, eq)] = pair.substr(eq + 1);
  }
  return out;
}

SolveRequest BuildRequest(const Problem& problem, const Solver& solver,
                          const std::map<std::string, std::string>& set) {
  const std::vector<OptionSpec> shared = search::SharedSearchOptionSpecs();
  const auto is_shared = [&shared](const std::string& key) {
    return std::any_of(shared.begin(), shared.end(),
                       [&key](const OptionSpec& s) { return s.key == key; });
  };
  const std::vector<OptionSpec> specs = solver.option_specs();
  const bool searches = std::any_of(
      specs.begin(), specs.end(),
      [](const OptionSpec& spec) { return spec.key == "search.strategy"; });
  // Per-solver raw settings: the problem file's first, then --set.
  std::map<std::string, std::map<std::string, std::string>> raw;
  for (auto it = problem.options.begin(); it != problem.options.end(); ++it) {
    for (auto kv = it.value().begin(); kv != it.value().end(); ++kv) {
      if (it.key() != "search") {
        raw[it.key()][kv.key()] = RawString(kv.value());
        continue;
      }
      // The shared search block applies to every solver that runs it.
      const std::string key = "search." + kv.key();
      search::RejectRemovedSearchOption(key, "options." + key);
      if (!is_shared(key)) {
        throw InputError("options." + key, "unknown shared search option");
      }
      if (searches) raw[solver.name()][key] = RawString(kv.value());
    }
  }
  SolveRequest request;
  for (const auto& [key, value] : set) {
    if (key == "max_iterations") {
      OptionSpec spec{key, OptionSpec::Type::kInt, nullptr, {}, ""};
      const int v = ParseOptionValue(spec, value, key).get<int>();
      if (v < 0) throw InputError(key, "must be non-negative");
      request.common.max_iterations = v;
    } else if (key == "max_time_s" || key == "tolerance") {
      OptionSpec spec{key, OptionSpec::Type::kDouble, nullptr, {}, ""};
      const double v = ParseOptionValue(spec, value, key).get<double>();
      if (!(v > 0)) throw InputError(key, "must be positive");
      (key == "tolerance" ? request.common.tolerance
                          : request.common.max_time_s) = v;
    } else if (key.rfind("search.", 0) == 0) {
      // The shared strategy's options mean the same for every backend that
      // runs it; a solver without it is its local method alone already.
      if (searches && is_shared(key)) {
        raw[solver.name()][key] = value;
      } else if (searches) {
        search::RejectRemovedSearchOption(key, key);
        throw InputError(key, "unknown shared search option");
      } else if (!(key == "search.strategy" && value == "none")) {
        throw InputError(key, "solver '" + solver.name() +
                                  "' runs no shared search (only "
                                  "search.strategy=none applies to it)");
      }
    } else {
      const size_t dot = key.find('.');
      const std::vector<std::string> names = SolverNames();
      if (dot == std::string::npos ||
          std::find(names.begin(), names.end(), key.substr(0, dot)) ==
              names.end()) {
        throw InputError(key,
                         "unknown option (expected max_iterations, "
                         "max_time_s, tolerance, search.<key> or "
                         "<solver>.<key>)");
      }
      raw[key.substr(0, dot)][key.substr(dot + 1)] = value;
    }
  }
  for (const auto& [name, settings] : raw) {
    for (const auto& [key, value] : settings) {
      if (key.rfind("search.", 0) != 0 && is_shared("search." + key)) {
        throw InputError(name + "." + key,
                         "is a shared search option: set search." + key);
      }
    }
    if (name == solver.name()) continue;
    const std::vector<std::string> names = SolverNames();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      throw InputError("options." + name, "solver not available in this build");
    }
    MakeSolver(name)->ResolveOptions(settings);  // validates only
  }
  request.options = solver.ResolveOptions(raw[solver.name()]);
  return request;
}

}  // namespace bladepath
