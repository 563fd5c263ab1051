#include <cmath>
#include <nlohmann/json.hpp>

#include "solvers/ceres/local_solve.h"
#include "solvers/search/moves.h"
#include "solvers/search/options.h"

namespace bladepath::ceres_backend {
namespace {

using nlohmann::json;

double PositiveDouble(const json& o, const std::string& prefix,
                      const std::string& key) {
  const double v = o.at(key).get<double>();
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw InputError(prefix + key, "must be positive and finite");
  }
  return v;
}

int IntAtLeast(const json& o, const std::string& prefix, const std::string& key,
               int min) {
  const int v = o.at(key).get<int>();
  if (v < min) {
    throw InputError(prefix + key, "must be at least " + std::to_string(min));
  }
  return v;
}

}  // namespace

Settings ReadSettings(const SolveRequest& request, bool energy_mode) {
  const json& o = request.options;
  const std::string prefix = energy_mode ? "ceres_energy." : "ceres.";
  Settings s;
  s.energy_mode = energy_mode;
  s.linear_solver = o.at("linear_solver").get<std::string>();
  ChooseLinearSolver(s.linear_solver, 3, 0);  // validates the name
  s.dense_max_waypoints = IntAtLeast(o, prefix, "dense_max_waypoints", 0);
  s.init = o.at("init").get<std::string>();
  s.directions = IntAtLeast(o, prefix, "multistart_directions", 0);
  s.threads = IntAtLeast(o, prefix, "threads", 1);
  if (energy_mode) {
    s.temperature = PositiveDouble(o, prefix, "temperature");
    s.face_temperature = PositiveDouble(o, prefix, "face_temperature");
    if (!o.at("theta_i").is_null()) s.theta_i = o.at("theta_i").get<double>();
    s.energy_minimizer = o.at("energy_minimizer").get<std::string>();
    s.run_iteration_cap = kEnergyRunIterationCap;
  } else {
    s.coarse_waypoints = IntAtLeast(o, prefix, "coarse_waypoints", 3);
    s.initial_weight = PositiveDouble(o, prefix, "initial_weight");
    s.max_weight = PositiveDouble(o, prefix, "max_weight");
    s.max_stages = IntAtLeast(o, prefix, "max_stages", 1);
    s.feasibility_tol = PositiveDouble(o, prefix, "feasibility_tol");
    s.project = o.at("project").get<bool>();
    s.polish = o.at("polish").get<bool>();
    // The local solver alone (search.strategy none): the straight start, no
    // search of any kind.
    if (search::LocalSolverAlone(o)) s.init = "straight";
    s.shared = search::ReadSharedOptions(o);
    s.merge_finalists = search::SearchOptionOn(o, "merge_finalists");
    s.shift_boundaries = !search::LocalSolverAlone(o);
  }
  const double tol = request.common.tolerance;
  s.function_tolerance =
      tol > 0.0 ? tol : (energy_mode ? kEnergyFunctionTolerance : 1e-12);
  return s;
}

std::vector<OptionSpec> SharedCeresOptionSpecs(
    const std::string& init_doc, const std::string& directions_doc) {
  using T = OptionSpec::Type;
  return {
      {"linear_solver",
       T::kString,
       "auto",
       {"auto", "dense_qr", "dense_normal_cholesky", "sparse_normal_cholesky"},
       "auto: dense_normal_cholesky up to dense_max_waypoints, SuiteSparse "
       "sparse_normal_cholesky above"},
      {"dense_max_waypoints", T::kInt, 12, {}, "auto switches to sparse above"},
      {"init",
       T::kString,
       "auto",
       {"auto", "multistart", "straight"},
       init_doc},
      {"multistart_directions", T::kInt, 8, {}, directions_doc},
  };
}

void SetEnergyMinimizer(const std::string& name,
                        ceres::Solver::Options* options) {
  if (name == "lbfgs") {
    options->minimizer_type = ceres::LINE_SEARCH;
    options->line_search_direction_type = ceres::LBFGS;
  } else if (name == "levenberg_marquardt") {
    // Ceres's own LM defaults: Jacobi scaling and diag(J^T J) damping.
    options->trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options->jacobi_scaling = true;
    options->min_lm_diagonal = 1e-6;
    options->max_lm_diagonal = 1e32;
    options->initial_trust_region_radius = 1e4;
  }  // "dogleg": the feasibility modes' settings
}

std::vector<OptionSpec> CeresOptionSpecs() {
  using T = OptionSpec::Type;
  std::vector<OptionSpec> specs = SharedCeresOptionSpecs(
      "auto: multistart; --init wins",
      "sideways push-out directions of the coarse multi-start");
  const std::vector<OptionSpec> own = {
      {"coarse_waypoints",
       T::kInt,
       17,
       {},
       "waypoints of the multi-start level"},
      {"initial_weight", T::kDouble, 1e4, {}, "first penalty weight w"},
      {"max_weight", T::kDouble, 1e14, {}, "largest penalty weight"},
      {"max_stages", T::kInt, 12, {}, "penalty stages at full N"},
      {"feasibility_tol",
       T::kDouble,
       1e-10,
       {},
       "violation (m) the penalty must reach before the final projection"},
      {"polish",
       T::kBool,
       true,
       {},
       "L-BFGS on the faces (Manifold) after the continuation"},
      {"project",
       T::kBool,
       true,
       {},
       "exact final projection onto the boundary"},
      {"merge_finalists",
       T::kBool,
       true,
       {},
       "the multi-start's runner-up stops once it is within 5 % of the "
       "part's size of the first finalist's path (docs/ceres.md)"},
      {"threads", T::kInt, 1, {}, "Ceres threads (1: deterministic)"},
  };
  specs.insert(specs.end(), own.begin(), own.end());
  for (OptionSpec& spec : search::SharedSearchOptionSpecs()) {
    specs.push_back(std::move(spec));
  }
  return specs;
}

}  // namespace bladepath::ceres_backend
