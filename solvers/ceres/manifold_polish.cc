#include <algorithm>
#include <cmath>

#include "solvers/ceres/local_solve.h"

namespace bladepath::ceres_backend {
namespace {

// With the active set fixed, held waypoints ride on their faces exactly
// (FaceManifold) and released ones are free: no penalty, so no weight
// conditioning. L-BFGS then learns the multiplier x face-curvature term of
// the Hessian that Gauss-Newton on the penalty drops (its convergence is
// only linear where that term is large, e.g. round a thin edge). Kept only
// if every waypoint stays feasible and the energy drops.
Polish PolishOnce(const Problem& problem, const PenaltyState& state,
                  const Settings& s, Budget* budget, Path* path,
                  std::vector<int>* violators) {
  Polish out;
  const int n = static_cast<int>(path->rows());
  const Solid& solid = *problem.solid;
  std::vector<std::unique_ptr<FaceManifold>> manifolds;
  for (int m = 0; m < solid.num_faces(); ++m) {
    manifolds.push_back(std::make_unique<FaceManifold>(&solid.face(m)));
  }
  Path trial = *path;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ls(po);
  SegmentCost segment;
  for (int i = 0; i < n; ++i) ls.AddParameterBlock(trial.data() + 3 * i, 3);
  ls.SetParameterBlockConstant(trial.data());
  ls.SetParameterBlockConstant(trial.data() + 3 * (n - 1));
  for (int i = 0; i + 1 < n; ++i) {
    ls.AddResidualBlock(&segment, nullptr, trial.data() + 3 * i,
                        trial.data() + 3 * (i + 1));
  }
  for (int i = 1; i + 1 < n; ++i) {
    const bool held =
        problem.feasibility == Feasibility::kOnSurface || state.faces[i].held;
    if (!held) continue;
    const FaceManifold& mf = *manifolds[state.faces[i].face];
    trial.row(i) = mf.ToSurface(trial.row(i).transpose()).transpose();
    ls.SetManifold(trial.data() + 3 * i, manifolds[state.faces[i].face].get());
  }
  out.energy_before = PathEnergy(trial);
  ceres::Solver::Options options;
  options.minimizer_type = ceres::LINE_SEARCH;
  options.line_search_direction_type = ceres::LBFGS;
  options.max_num_iterations =
      std::max(0, std::min(budget->RunCap(), kPolishIterations));
  options.max_solver_time_in_seconds = budget->RemainingTime();
  // Stop on stationarity relative to the path's own force scale.
  double force = 0.0;
  for (int i = 1; i + 1 < n; ++i) {
    force = std::max(
        force,
        (2.0 * trial.row(i) - trial.row(i - 1) - trial.row(i + 1)).norm());
  }
  options.function_tolerance = 1e-20;
  options.gradient_tolerance = kPolishGradientTol * force;
  options.parameter_tolerance = 1e-16;
  options.num_threads = s.threads;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &ls, &summary);
  out.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  budget->Add(out.iterations);
  out.energy_after = PathEnergy(trial);
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.message;
  if (summary.termination_type == ceres::FAILURE ||
      summary.termination_type == ceres::USER_FAILURE || !trial.allFinite()) {
    return out;
  }
  // Feasible: free waypoints outside, held ones on the bounding part.
  violators->clear();
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 p = trial.row(i).transpose();
    if (ViolationProxy(solid, p, problem.feasibility) > s.feasibility_tol) {
      violators->push_back(i);
    }
  }
  if (!violators->empty()) return out;
  if (out.energy_after <
      ProjectedEnergy(problem, *path) * (1.0 - kPolishGain)) {
    *path = trial;
    out.accepted = true;
  }
  return out;
}

}  // namespace

Polish PolishOnFaces(const Problem& problem, PenaltyState state,
                     const Settings& s, Budget* budget, Path* path) {
  Polish total;
  // The polish rides on the faces alone and would undo the robot's rows
  // (constraint sets): with a robot the continuation's path stands.
  if (problem.robot) return total;
  std::vector<int> violators;
  for (int round = 0; round < kPolishRounds && !budget->Exhausted(); ++round) {
    const Polish p = PolishOnce(problem, state, s, budget, path, &violators);
    const int used = total.iterations + p.iterations;
    const double before = round == 0 ? p.energy_before : total.energy_before;
    total = p;
    total.iterations = used;
    total.energy_before = before;
    if (p.accepted || violators.empty()) break;
    for (const int i : violators) {
      const Vec3 q = path->row(i).transpose();
      state.faces[i].face = AssignFace(*problem.solid, q, problem.feasibility);
      state.faces[i].held = true;
    }
  }
  return total;
}

}  // namespace bladepath::ceres_backend
