// The seed's energy E = E_l + E_c (its penalty network at fixed
// temperatures) minimised by Ceres: a different algorithm from the ceres
// backend's constrained problem, hence a solver of its own (docs/ceres.md).

#include <ceres/ceres.h>

#include <limits>

#include "solvers/ceres/local_solve.h"
#include "solvers/registry.h"
#include "solvers/search/starts.h"

namespace bladepath {
namespace {

using ceres_backend::Budget;
using ceres_backend::Settings;
using nlohmann::json;
namespace cb = ceres_backend;

// max |grad E| / max(|grad E_l| + |grad E_c|) to be converged.
constexpr double kEnergyStationarityTol = 1e-6;

SolveResult SolveEnergy(const Problem& problem, const SolveRequest& request,
                        const Settings& s, Budget* budget) {
  SolveResult result;
  json& details = result.details;
  const int n = problem.num_waypoints;
  const nn_sa::PenaltyNetwork network =
      s.theta_i ? nn_sa::PenaltyNetwork(*problem.solid, *s.theta_i)
                : nn_sa::PenaltyNetwork(*problem.solid);
  nn_sa::Temperatures temperatures;
  temperatures.output = s.temperature;
  temperatures.faces =
      Eigen::VectorXd::Constant(problem.solid->num_faces(), s.face_temperature);
  auto seed_energy = [&](const Path& path, double* penalty) {
    *penalty = 0.0;
    for (int i = 1; i + 1 < n; ++i) {
      *penalty += network.Penalty(path.row(i).transpose(), temperatures);
    }
    return PathEnergy(path) + *penalty;
  };

  std::string init = s.init == "auto" ? "straight" : s.init;
  if (request.initial_path) init = "warm_start";
  std::vector<Path> candidates;
  if (init == "warm_start") {
    candidates.push_back(search::WarmStart(problem, *request.initial_path));
  } else if (init == "straight") {
    candidates.push_back(StraightLinePath(problem));
  } else {
    candidates = search::PushOutPaths(problem, n, s.directions);
  }
  int chosen = -1;
  double best = std::numeric_limits<double>::infinity();
  ceres::Solver::Summary chosen_summary;
  json energies = json::array();
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (k > 0 && budget->Exhausted()) break;
    cb::PathLeastSquares ls(&candidates[k], &network, &temperatures);
    const ceres::Solver::Summary summary = ls.Run(s, n, budget);
    double penalty = 0.0;
    const double e = summary.termination_type == ceres::FAILURE
                         ? std::numeric_limits<double>::infinity()
                         : seed_energy(candidates[k], &penalty);
    energies.push_back(std::isfinite(e) ? json(e) : json(nullptr));
    if (chosen < 0 || e < best) {
      best = e;
      chosen = static_cast<int>(k);
      chosen_summary = summary;
    }
  }
  result.waypoints = candidates[chosen];
  result.status = cb::MapTermination(chosen_summary.termination_type,
                                     budget->TimeExhausted());
  result.iterations = budget->used();
  // Gauss-Newton on sqrt(C) is a poor model where the sigmoids saturate, so
  // the function tolerance can fire on a slow crawl: claim convergence only
  // if grad E = grad E_l + grad E_c vanishes too (relative to its parts).
  double worst = 0.0, scale = 0.0;
  for (int i = 1; i + 1 < n; ++i) {
    const Path& w = result.waypoints;
    const Vec3 p = w.row(i).transpose();
    const Vec3 gl =
        2.0 * (2.0 * p - w.row(i - 1).transpose() - w.row(i + 1).transpose());
    const Vec3 gc = network.PenaltyGradient(p, temperatures);
    worst = std::max(worst, (gl + gc).norm());
    scale = std::max(scale, gl.norm() + gc.norm());
  }
  const double stationarity = scale > 0.0 ? worst / scale : 0.0;
  if (result.status == SolveStatus::kConverged &&
      stationarity > kEnergyStationarityTol) {
    result.status = SolveStatus::kAcceptable;
  }
  details["stationarity"] = stationarity;
  double penalty = 0.0;
  const double e = seed_energy(result.waypoints, &penalty);
  details["mode"] = "energy";
  details["init"] = init;
  details["seed_energy"] = e;
  details["penalty_sum"] = penalty;
  details["temperature"] = s.temperature;
  details["face_temperature"] = s.face_temperature;
  details["theta_i"] = network.theta_i();
  details["candidate_energies"] = energies;
  details["chosen"] = chosen;
  details["minimizer"] = s.energy_minimizer;
  details["linear_solver"] =
      ceres::LinearSolverTypeToString(chosen_summary.linear_solver_type_used);
  details["last_message"] = chosen_summary.message;
  return result;
}

std::vector<OptionSpec> EnergyOptionSpecs() {
  using T = OptionSpec::Type;
  std::vector<OptionSpec> specs = cb::SharedCeresOptionSpecs(
      "auto: straight (eq. 15); multistart: the straight line and its "
      "push-outs, the lowest E wins; --init wins",
      "sideways push-out directions of the multi-start");
  const std::vector<OptionSpec> own = {
      {"threads", T::kInt, 1, {}, "Ceres threads (1: deterministic)"},
      {"temperature", T::kDouble, 0.05, {}, "output temperature T_0"},
      {"face_temperature",
       T::kDouble,
       0.05,
       {},
       "Interlayer 2 temperature T_m, every face"},
      {"theta_i",
       T::kDouble,
       nullptr,
       {},
       "output threshold (unset: -(M - 1/2))"},
      {"energy_minimizer",
       T::kString,
       "lbfgs",
       {"lbfgs", "levenberg_marquardt", "dogleg"},
       "Ceres line-search L-BFGS or a trust region"},
  };
  specs.insert(specs.end(), own.begin(), own.end());
  return specs;
}

SolveResult SolveCeresEnergy(const Problem& problem,
                             const SolveRequest& request) {
  Settings s = cb::ReadSettings(request, true);
  s.initial_radius = cb::kInitialRadiusFactor * problem.Size();
  Budget budget(request.common);
  SolveResult result = SolveEnergy(problem, request, s, &budget);
  result.options = request.options;
  return result;
}

}  // namespace

// The seed's E = E_l + E_c (its penalty network at fixed temperatures)
// minimised by Ceres from the straight line: a different algorithm from
// `ceres`, so a solver of its own (docs/ceres.md).
std::unique_ptr<Solver> MakeCeresEnergySolver() {
  // Its energy has no term for a gap off the surface.
  return MakeFunctionSolver("ceres_energy", EnergyOptionSpecs, SolveCeresEnergy,
                            Capabilities{{Feasibility::kOutside}});
}

}  // namespace bladepath
