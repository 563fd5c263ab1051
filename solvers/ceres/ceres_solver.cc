#include "solvers/ceres/ceres_solver.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

#include "nn_sa/penalty_network.h"
#include "problems/metrics.h"
#include "solvers/ceres/ceres_internal.h"
#include "solvers/ceres/cost_functions.h"
#include "solvers/cut_search.h"
#include "solvers/detour_start.h"
#include "solvers/discrete_start.h"
#include "solvers/registry.h"
#include "solvers/search/budget.h"
#include "solvers/search/resample.h"
#include "solvers/search/settled_cache.h"

namespace bladepath {
namespace {

namespace cb = ceres_backend;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

constexpr int kRunIterationCap = 500;  // per Ceres run, when no budget is set
// Energy mode: the sigmoid plateaus make progress slow but steady; stop on
// stationarity (gradient), not on a stalled cost.
constexpr int kEnergyRunIterationCap = 5000;
constexpr double kEnergyFunctionTolerance = 1e-16;
// The coarse multi-start only ranks basins: one stage, loose tolerances.
constexpr double kCoarseTolFactor = 1e-4;  // violation tolerance x size
constexpr int kCoarseStages = 1;
// Per multi-start candidate. 4 ranked the finalists as 8 did on every
// problem measured (docs/ceres.md), with a third fewer iterations.
constexpr int kScreenIterations = 4;
constexpr int kFinalists = 2;
constexpr int kPolishIterations = 2000;
constexpr int kPolishRounds = 3;
constexpr int kPolishAfterIterations = 100;
constexpr double kPolishGradientTol = 1e-9;  // x max |2P_i - P_i-1 - P_i+1|
// The polish replaces the continuation's path only if it is clearly lower
// (otherwise the continuation's, more stationary, path is kept).
constexpr double kPolishGain = 1e-10;
// The runner-up finalist is refined at N too if its coarse energy is within
// kRefineMargin of the best, and more than kSameBasin (same basin) above it.
constexpr double kRefineMargin = 0.25;
constexpr double kSameBasin = 1e-6;
constexpr double kCoarseFunctionTolerance = 1e-8;
// First trust-region radius (m) x size: a step that far along a curved face
// is already poorly modelled by its linearisation.
constexpr double kInitialRadiusFactor = 0.05;
// The coarse multi-start's runs start from push-outs of the straight line,
// whose first Gauss-Newton steps overshoot. Dogleg measures its radius in the
// norm scaled by sqrt(diag J^T J), which max_lm_diagonal caps at 1e-3, so the
// radius above admits far longer steps than it says; at full size the first
// 10-11 iterations of such a run were rejected steps while it shrank
// (docs/ceres.md). A hundredth of it at the coarse level avoids most of them.
constexpr double kCoarseRadiusFactor = 0.01;
constexpr double kSwitchRatio = 0.5;  // hysteresis of face re-assignment
// Energy mode: max |grad E| / max(|grad E_l| + |grad E_c|) to be converged.
constexpr double kEnergyStationarityTol = 1e-6;
constexpr int kMaxShiftPasses = 50;  // face-boundary local search
constexpr double kShiftGain = 1e-8;  // relative energy drop to keep a shift
constexpr double kShiftFunctionTolerance = 1e-10;
constexpr int kShiftIterations = 20;  // per boundary-shift trial
// Active waypoints pulled in from further outside than this x tol are
// released (their constraint does not bind).
constexpr double kReleaseFactor = 0.1;

struct Settings {
  bool energy_mode = false;
  std::string linear_solver;
  int dense_max_waypoints = 0;
  std::string init;
  int directions = 0;
  int coarse_waypoints = 0;
  double initial_weight = 0.0;
  double max_weight = 0.0;
  int max_stages = 0;
  double feasibility_tol = 0.0;
  bool project = true;
  bool polish = true;
  bool reuse_settled = true;
  bool merge_finalists = true;
  bool cut_search = true;
  bool discrete_start = true;
  bool detour_start = true;
  int threads = 1;
  double temperature = 0.0;
  double face_temperature = 0.0;
  std::optional<double> theta_i;
  std::string energy_minimizer;
  double function_tolerance = 0.0;
  double initial_radius = 1.0;  // metres
  int run_iteration_cap = kRunIterationCap;
};

double PositiveDouble(const json& o, const std::string& key) {
  const double v = o.at(key).get<double>();
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw InputError("ceres." + key, "must be positive and finite");
  }
  return v;
}

int IntAtLeast(const json& o, const std::string& key, int min) {
  const int v = o.at(key).get<int>();
  if (v < min) {
    throw InputError("ceres." + key, "must be at least " + std::to_string(min));
  }
  return v;
}

Settings ReadSettings(const SolveRequest& request) {
  const json& o = request.options;
  Settings s;
  s.energy_mode = o.at("mode").get<std::string>() == "energy";
  s.linear_solver = o.at("linear_solver").get<std::string>();
  cb::ChooseLinearSolver(s.linear_solver, 3, 0);  // validates the name
  s.dense_max_waypoints = IntAtLeast(o, "dense_max_waypoints", 0);
  s.init = o.at("init").get<std::string>();
  s.directions = IntAtLeast(o, "multistart_directions", 0);
  s.coarse_waypoints = IntAtLeast(o, "coarse_waypoints", 3);
  s.initial_weight = PositiveDouble(o, "initial_weight");
  s.max_weight = PositiveDouble(o, "max_weight");
  s.max_stages = IntAtLeast(o, "max_stages", 1);
  s.feasibility_tol = PositiveDouble(o, "feasibility_tol");
  s.project = o.at("project").get<bool>();
  s.polish = o.at("polish").get<bool>();
  s.reuse_settled = o.at("reuse_settled").get<bool>();
  s.merge_finalists = o.at("merge_finalists").get<bool>();
  s.cut_search = o.at("cut_search").get<bool>();
  s.discrete_start = o.at("discrete_start").get<bool>();
  s.detour_start = o.at("detour_start").get<bool>();
  s.threads = IntAtLeast(o, "threads", 1);
  s.temperature = PositiveDouble(o, "temperature");
  s.face_temperature = PositiveDouble(o, "face_temperature");
  if (!o.at("theta_i").is_null()) s.theta_i = o.at("theta_i").get<double>();
  s.energy_minimizer = o.at("energy_minimizer").get<std::string>();
  const double tol = request.common.tolerance;
  s.function_tolerance =
      tol > 0.0 ? tol : (s.energy_mode ? kEnergyFunctionTolerance : 1e-12);
  if (s.energy_mode) s.run_iteration_cap = kEnergyRunIterationCap;
  return s;
}

using search::Budget;

// Energy mode: E_c's sigmoids make Gauss-Newton a poor model (measured on
// the tip at T = 0.1..1: dogleg 600-1200 iterations, LM 240-390, L-BFGS on
// the same residuals 80-110 to the same stationary points).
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

// Stops a Ceres run once every waypoint of `path` is within `distance` of
// `reference` (the run then reports USER_SUCCESS).
class NearPathStop : public ceres::IterationCallback {
 public:
  NearPathStop(const Path* path, const Path* reference, double distance)
      : path_(path), reference_(reference), distance_(distance) {}
  ceres::CallbackReturnType operator()(
      const ceres::IterationSummary&) override {
    if (LargestWaypointDistance(*path_, *reference_) > distance_) {
      return ceres::SOLVER_CONTINUE;
    }
    reached_ = true;
    return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
  }
  bool reached() const { return reached_; }

 private:
  const Path* path_;
  const Path* reference_;
  double distance_;
  bool reached_ = false;
};

// One Ceres problem whose parameter blocks are the rows of a path.
class PathLeastSquares {
 public:
  // Feasibility modes: segments plus a penalty per free waypoint.
  PathLeastSquares(const Problem& problem, Path* path)
      : problem_(ProblemOptions()) {
    AddWaypoints(path);
    const int n = static_cast<int>(path->rows());
    // Every waypoint starts active on its nearest face: the inactive hinge
    // gives Gauss-Newton no curvature, and waypoints of a fresh path that
    // are not held get released after the first stage.
    state_.faces.assign(n, {0, true});
    for (int i = 1; i + 1 < n; ++i) {
      const Vec3 p = path->row(i).transpose();
      state_.faces[i].face =
          cb::AssignFace(*problem.solid, p, problem.feasibility);
      if (problem.feasibility == Feasibility::kOutside) {
        costs_.push_back(
            std::make_unique<cb::OutsideCost>(problem.solid.get(), &state_, i));
      } else {
        costs_.push_back(std::make_unique<cb::OnSurfaceCost>(
            problem.solid.get(), &state_, i));
      }
      problem_.AddResidualBlock(costs_.back().get(), nullptr, Block(path, i));
    }
  }

  // Energy mode: segments plus sqrt(C_i) per free waypoint.
  PathLeastSquares(Path* path, const nn_sa::PenaltyNetwork* network,
                   const nn_sa::Temperatures* temperatures)
      : problem_(ProblemOptions()) {
    AddWaypoints(path);
    const int n = static_cast<int>(path->rows());
    for (int i = 1; i + 1 < n; ++i) {
      costs_.push_back(
          std::make_unique<cb::NetworkPenaltyCost>(network, temperatures));
      problem_.AddResidualBlock(costs_.back().get(), nullptr, Block(path, i));
    }
  }

  cb::PenaltyState& state() { return state_; }

  // `stop` (optional) is polled after every iteration, with the path's
  // blocks up to date.
  ceres::Solver::Summary Run(const Settings& s, int num_waypoints,
                             Budget* budget,
                             ceres::IterationCallback* stop = nullptr) {
    ceres::Solver::Options options;
    options.linear_solver_type = cb::ChooseLinearSolver(
        s.linear_solver, num_waypoints, s.dense_max_waypoints);
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    // Eigen for dense: small systems, no BLAS thread pool (LAPACK through
    // OpenBLAS cost ~10 ms on its first call here).
    options.dense_linear_algebra_library_type = ceres::EIGEN;
    options.num_threads = s.threads;
    options.max_num_iterations =
        std::max(0, std::min(budget->RunCap(), s.run_iteration_cap));
    options.max_solver_time_in_seconds = budget->RemainingTime();
    // Dogleg on unscaled metres: the step is the full Gauss-Newton step
    // whenever it fits the radius. (LM damps by diag(J^T J), which the
    // penalty weight inflates, and then crawls on the path's soft modes.)
    options.trust_region_strategy_type = ceres::DOGLEG;
    options.jacobi_scaling = false;
    // Dogleg regularises its Gauss-Newton solve by mu diag(J^T J) with mu >=
    // 1e-8; the penalty weight makes that damping swamp the path's softest
    // mode (stiffness ~ (pi / N)^2) and convergence crawls. J^T J is
    // positive definite (fixed ends), so cap the diagonal used.
    options.min_lm_diagonal = 1e-14;
    options.max_lm_diagonal = 1e-6;
    options.initial_trust_region_radius = s.initial_radius;
    if (s.energy_mode) SetEnergyMinimizer(s.energy_minimizer, &options);
    options.function_tolerance = s.function_tolerance;
    options.gradient_tolerance = 1e-16;
    options.parameter_tolerance = 1e-12;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    if (stop != nullptr) {
      options.callbacks.push_back(stop);
      options.update_state_every_iteration = true;
    }
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem_, &summary);
    // summary.iterations holds iteration 0 (the start) as well.
    budget->Add(std::max(0, static_cast<int>(summary.iterations.size()) - 1));
    return summary;
  }

 private:
  static ceres::Problem::Options ProblemOptions() {
    ceres::Problem::Options o;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    // The blocks are built here, distinct and sized correctly; Ceres's
    // per-block checks cost ~ms at N = 1e4.
    o.disable_all_safety_checks = true;
    return o;
  }
  static double* Block(Path* path, int i) { return path->data() + 3 * i; }

  void AddWaypoints(Path* path) {
    const int n = static_cast<int>(path->rows());
    for (int i = 0; i < n; ++i) problem_.AddParameterBlock(Block(path, i), 3);
    problem_.SetParameterBlockConstant(Block(path, 0));
    problem_.SetParameterBlockConstant(Block(path, n - 1));
    for (int i = 0; i + 1 < n; ++i) {
      problem_.AddResidualBlock(&segment_, nullptr, Block(path, i),
                                Block(path, i + 1));
    }
  }

  // Cost functions outlive problem_ (members are destroyed in reverse).
  cb::SegmentCost segment_;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  cb::PenaltyState state_;
  ceres::Problem problem_;
};

// What a penalty continuation did.
struct Continuation {
  SolveStatus status = SolveStatus::kAcceptable;
  bool met_tolerance = false;
  int stages = 0;
  double weight = 0.0;
  double violation = std::numeric_limits<double>::infinity();
  int reassignments = 0;
  std::string message;
  std::string linear_solver;
  cb::PenaltyState state;  // final weight, faces and activity
  bool merged = false;     // stopped within reach of `merge_with`
  bool settled = false;    // stopped in a settled result's state
};

// Stages of increasing weight; after each, waypoints switch to a clearly
// better face. Ends when no waypoint switched and the violation proxy is
// <= tol. The weight grows by the factor that 1/w scaling of the violation
// predicts (twice over), clamped to [10, 1e6].
// `start` (optional) replaces the nearest-face assignment. `merge_with`
// (optional): stop as soon as the path is within kAnotherBasinDistance x
// size of it, i.e. in its basin (Continuation::merged). `settled` (optional):
// after each stage whose run converged, within kPolishAfterIterations
// iterations so far, whether the updated state is a settled result's; if so,
// stop there (Continuation::settled).
using StateProbe = std::function<bool(const cb::PenaltyState&, const Path&)>;
Continuation Continue(const Problem& problem, Path* path, const Settings& s,
                      double tol, int max_stages, Budget* budget,
                      double initial_weight,
                      const cb::PenaltyState* start = nullptr,
                      const Path* merge_with = nullptr,
                      const StateProbe* settled = nullptr) {
  const int n = static_cast<int>(path->rows());
  const int used_before = budget->used();
  if (budget->Exhausted()) {  // before building a problem that cannot run
    Continuation out;
    out.status =
        cb::MapTermination(ceres::NO_CONVERGENCE, budget->TimeExhausted());
    if (start != nullptr) out.state = *start;
    return out;
  }
  const double build_start = budget->Elapsed();
  PathLeastSquares ls(problem, path);
  // A Ceres run costs at least about what building its problem did (both
  // scale with N, and a run cannot stop inside its first iteration): do not
  // start one that the time budget cannot cover.
  const double build_cost = budget->Elapsed() - build_start;
  cb::PenaltyState& state = ls.state();
  if (start != nullptr) {
    state.faces = start->faces;
  }
  Continuation out;
  std::unique_ptr<NearPathStop> merge;
  if (merge_with != nullptr) {
    merge = std::make_unique<NearPathStop>(
        path, merge_with, kAnotherBasinDistance * problem.Size());
  }
  double weight = initial_weight;
  for (int stage = 0; stage < max_stages; ++stage) {
    if (budget->Exhausted() || budget->RemainingTime() < build_cost) {
      out.status = cb::MapTermination(
          ceres::NO_CONVERGENCE,
          budget->TimeExhausted() || budget->RemainingTime() < build_cost);
      break;
    }
    state.sqrt_weight = std::sqrt(weight);
    out.weight = weight;
    const ceres::Solver::Summary summary = ls.Run(s, n, budget, merge.get());
    ++out.stages;
    if (merge != nullptr && merge->reached()) {
      out.merged = true;
      out.status = SolveStatus::kConverged;
      break;
    }
    out.message = summary.message;
    out.linear_solver =
        ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
    if (summary.termination_type == ceres::FAILURE ||
        summary.termination_type == ceres::USER_FAILURE) {
      out.status = SolveStatus::kNumericalError;
      break;
    }
    int changes = 0;
    double violation = 0.0;
    for (int i = 1; i + 1 < n; ++i) {
      const Vec3 p = path->row(i).transpose();
      const std::vector<double> v =
          cb::FaceViolations(*problem.solid, p, problem.feasibility);
      const int best =
          static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
      if (best != state.faces[i].face &&
          v[best] < kSwitchRatio * v[state.faces[i].face]) {
        state.faces[i].face = best;
        ++changes;
      }
      if (problem.feasibility == Feasibility::kOutside) {
        const double phi =
            cb::Normalised(problem.solid->face(state.faces[i].face), p).phi;
        if (state.faces[i].held && phi < -kReleaseFactor * tol) {
          state.faces[i].held = false;
          ++changes;
        } else if (!state.faces[i].held && phi > 0.0) {
          state.faces[i].held = true;
          ++changes;
        }
      }
      violation = std::max(violation, v[best]);
    }
    out.violation = violation;
    out.reassignments += changes;
    if (settled != nullptr && summary.termination_type == ceres::CONVERGENCE &&
        budget->used() - used_before <= kPolishAfterIterations &&
        (*settled)(state, *path)) {
      out.settled = true;
      out.status = SolveStatus::kConverged;
      break;
    }
    if (summary.termination_type == ceres::NO_CONVERGENCE) {
      out.status =
          cb::MapTermination(ceres::NO_CONVERGENCE, budget->TimeExhausted());
      break;
    }
    if (changes == 0 && violation <= tol) {
      out.met_tolerance = true;
      out.status = SolveStatus::kConverged;
      break;
    }
    if (violation > tol) {
      if (weight >= s.max_weight) break;  // cannot tighten further
      const double factor = std::clamp(2.0 * violation / tol, 10.0, 1e6);
      weight = std::min(s.max_weight, weight * factor);
    }
  }
  out.state = state;
  return out;
}

// The exact last step: inside waypoints (outside mode) or all waypoints
// (on_surface) onto the nearest boundary point. Returns the largest move.
double ProjectPath(const Problem& problem, Path* path, int* moved) {
  double largest = 0.0;
  *moved = 0;
  for (int i = 1; i + 1 < path->rows(); ++i) {
    const Vec3 p = path->row(i).transpose();
    const Vec3 q = problem.feasibility == Feasibility::kOutside
                       ? problem.solid->ProjectOutside(p)
                       : problem.solid->ProjectOntoBoundary(p);
    const double d = (q - p).norm();
    if (d > 0.0) {
      ++*moved;
      largest = std::max(largest, d);
      path->row(i) = q.transpose();
    }
  }
  return largest;
}

double ProjectedEnergy(const Problem& problem, Path path) {
  int moved = 0;
  ProjectPath(problem, &path, &moved);
  return PathEnergy(path);
}

// Face assignment is a combinatorial choice the continuation only improves
// locally (a waypoint keeps its face unless another is clearly better).
// Where consecutive held waypoints change face, try moving the boundary by
// one waypoint either way; keep a move if the projected energy drops.
struct ShiftOutcome {
  int flips = 0;
  // The last pass found no shift that lowers the energy of `searched`.
  bool complete = false;
  cb::PenaltyState searched;
};

// `settled(state, path)`: whether that assignment next to that path is a
// settled result's (whose shifts were already searched). If it is, the
// search stops there and leaves `path` and `c` for the caller to replace.
ShiftOutcome ShiftFaceBoundaries(
    const Problem& problem, const Settings& s, Budget* budget, Path* path,
    Continuation* c,
    const std::function<bool(const cb::PenaltyState&, const Path&)>& settled) {
  ShiftOutcome out;
  if (!c->met_tolerance || budget->Exhausted()) return out;
  const int n = static_cast<int>(path->rows());
  // Trials are one loose stage each; the accepted assignment is then solved
  // to full precision. The gain threshold is far above a trial's error.
  Settings loose = s;
  loose.function_tolerance = kShiftFunctionTolerance;
  loose.run_iteration_cap = kShiftIterations;
  const double loose_tol = kCoarseTolFactor * problem.Size();
  double best = ProjectedEnergy(problem, *path);
  cb::PenaltyState state = c->state;
  Path best_path = *path;
  int flips = 0;
  for (int pass = 0; pass < kMaxShiftPasses; ++pass) {
    bool improved = false;
    if (budget->Exhausted()) break;
    for (int i = 1; i + 2 < n && !budget->Exhausted(); ++i) {
      if (state.faces[i].face == state.faces[i + 1].face ||
          !state.faces[i].held || !state.faces[i + 1].held) {
        continue;
      }
      for (int side = 0; side < 2; ++side) {
        cb::PenaltyState trial = state;
        if (side == 0) {
          trial.faces[i].face = trial.faces[i + 1].face;
        } else {
          trial.faces[i + 1].face = trial.faces[i].face;
        }
        Path candidate = best_path;
        const Continuation t = Continue(problem, &candidate, loose, loose_tol,
                                        1, budget, s.initial_weight, &trial);
        if (t.status == SolveStatus::kNumericalError) continue;
        const double e = ProjectedEnergy(problem, candidate);
        if (e < best * (1.0 - kShiftGain)) {
          state = t.state;
          best_path = candidate;
          best = e;
          improved = true;
          ++flips;
          break;
        }
      }
      if (improved && settled(state, best_path)) {
        out.flips = flips;
        return out;
      }
    }
    if (!improved) {
      out.complete = !budget->Exhausted();
      break;
    }
  }
  out.flips = flips;
  out.searched = state;
  if (flips == 0) return out;
  const int stages = c->stages, reassignments = c->reassignments;
  *path = best_path;
  *c = Continue(problem, path, s, s.feasibility_tol, s.max_stages, budget,
                s.initial_weight, &state);
  c->stages += stages;
  c->reassignments += reassignments;
  return out;
}

// What the manifold polish did.
struct Polish {
  bool accepted = false;
  bool converged = false;  // Ceres reported CONVERGENCE
  std::string message;
  int iterations = 0;
  double energy_before = 0.0;
  double energy_after = 0.0;
};

// With the active set fixed, held waypoints ride on their faces exactly
// (FaceManifold) and released ones are free: no penalty, so no weight
// conditioning. L-BFGS then learns the multiplier x face-curvature term of
// the Hessian that Gauss-Newton on the penalty drops (its convergence is
// only linear where that term is large, e.g. round a thin edge). Kept only
// if every waypoint stays feasible and the energy drops.
Polish PolishOnce(const Problem& problem, const cb::PenaltyState& state,
                  const Settings& s, Budget* budget, Path* path,
                  std::vector<int>* violators) {
  Polish out;
  const int n = static_cast<int>(path->rows());
  const Solid& solid = *problem.solid;
  std::vector<std::unique_ptr<cb::FaceManifold>> manifolds;
  for (int m = 0; m < solid.num_faces(); ++m) {
    manifolds.push_back(std::make_unique<cb::FaceManifold>(&solid.face(m)));
  }
  Path trial = *path;
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem ls(po);
  cb::SegmentCost segment;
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
    const cb::FaceManifold& mf = *manifolds[state.faces[i].face];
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
    if (cb::ViolationProxy(solid, p, problem.feasibility) > s.feasibility_tol) {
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

// Free waypoints that the polish moves inside are held on their nearest
// face and the polish is repeated (a few rounds at most).
Polish PolishOnFaces(const Problem& problem, cb::PenaltyState state,
                     const Settings& s, Budget* budget, Path* path) {
  Polish total;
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
      state.faces[i].face =
          cb::AssignFace(*problem.solid, q, problem.feasibility);
      state.faces[i].held = true;
    }
  }
  return total;
}

// One start refined at full N: continuation, boundary shifts, polish.
struct Refined {
  Path path;
  Continuation c;
  int flips = 0;
  Polish polish;
  double energy = std::numeric_limits<double>::infinity();
};

bool SameAssignment(const cb::PenaltyState& a, const cb::PenaltyState& b) {
  return search::SameAssignment(a.faces, b.faces);
}

// The results one solve has settled, each under the states (assignment and
// path) it is known to follow from: the one its boundary shifts could not
// improve, and the one its continuation ended in. The cut search's trials
// mostly lead back to the incumbent.
using SettledResults = search::SettledCache<Refined>;

// The settled result reached from `state` next to `path`, or null.
const Refined* FindSettled(const SettledResults& settled,
                           const cb::PenaltyState& state, const Path& path) {
  return settled.Find(state.faces, path.middleRows(1, path.rows() - 2));
}

// need_energy: compare with another start (costs a full projection).
// `settled` (optional): results to reuse, and to add this one to.
Refined RefineAtN(const Problem& problem, const Settings& s, Budget* budget,
                  const Path& start, bool need_energy,
                  SettledResults* settled = nullptr) {
  Refined r;
  r.path = start;
  const int used = budget->used();
  // A stage that lands in a settled result's state ends the run there: the
  // rest of the continuation would lead to that result.
  const Refined* known = nullptr;
  const StateProbe reached = [&](const cb::PenaltyState& state,
                                 const Path& path) {
    known = FindSettled(*settled, state, path);
    return known != nullptr;
  };
  r.c = Continue(problem, &r.path, s, s.feasibility_tol, s.max_stages, budget,
                 s.initial_weight, nullptr, nullptr,
                 settled != nullptr ? &reached : nullptr);
  const int continuation_iterations = budget->used() - used;
  // Polish only where Gauss-Newton crawled: an iteration limit, or many
  // iterations for the continuation (the boundary shifts' trials do not
  // count: they are many short runs, not a crawl).
  const bool crawled = r.c.status == SolveStatus::kIterationLimit ||
                       continuation_iterations > kPolishAfterIterations;
  // A run that would polish does not reuse (the settled results did not).
  const bool reuse = settled != nullptr && !(s.polish && crawled);
  const auto find = [&](const cb::PenaltyState& state, const Path& path) {
    return reuse ? FindSettled(*settled, state, path) : nullptr;
  };
  if (!r.c.settled && r.c.met_tolerance) known = find(r.c.state, r.path);
  const cb::PenaltyState continued = r.c.state;
  const Path continued_path = r.path;
  ShiftOutcome shifts;
  if (known == nullptr) {
    shifts = ShiftFaceBoundaries(
        problem, s, budget, &r.path, &r.c,
        [&](const cb::PenaltyState& state, const Path& path) {
          known = find(state, path);
          return known != nullptr;
        });
  }
  if (known != nullptr) {
    ++settled->reuses;
    return *known;
  }
  r.flips = shifts.flips;
  if (s.polish && crawled && !budget->Exhausted()) {
    r.polish = PolishOnFaces(problem, r.c.state, s, budget, &r.path);
  }
  if (need_energy || settled != nullptr) {
    r.energy = ProjectedEnergy(problem, r.path);
  }
  // Reusable only if the shifts were searched from the assignment the
  // result ends with, and nothing after them (the polish) ran.
  if (settled != nullptr && shifts.complete && r.polish.iterations == 0 &&
      r.c.met_tolerance && SameAssignment(shifts.searched, r.c.state)) {
    std::vector<std::pair<search::FaceAssignment, Path>> keys = {
        {r.c.state.faces, r.path}};
    if (shifts.flips > 0) keys.emplace_back(continued.faces, continued_path);
    settled->Add(keys, r);
  }
  return r;
}

Path StraightPath(const Problem& problem) { return StraightLinePath(problem); }

// --init: N x 3 with the problem's own end points (held fixed).
Path WarmStart(const Problem& problem, const Path& initial) {
  if (initial.rows() != problem.num_waypoints || !initial.allFinite()) {
    throw InputError(
        "init", "expected " + std::to_string(problem.num_waypoints) +
                    " finite waypoints, got " + std::to_string(initial.rows()));
  }
  Path path = initial;
  path.row(0) = problem.start.transpose();
  path.row(path.rows() - 1) = problem.goal.transpose();
  return path;
}

SolveResult SolveFeasibility(const Problem& problem,
                             const SolveRequest& request, const Settings& s,
                             Budget* budget) {
  SolveResult result;
  json& details = result.details;
  const int n = problem.num_waypoints;
  Path path;
  std::vector<Path> also_refine;  // a distinct near-tied finalist, at N
  std::string init = s.init == "auto" ? "multistart" : s.init;
  if (request.initial_path) init = "warm_start";
  details["init"] = init;
  if (init == "warm_start") {
    path = WarmStart(problem, *request.initial_path);
  } else if (init == "straight") {
    path = StraightPath(problem);
  } else {
    // Coarse multi-start: each candidate tightened by a short continuation,
    // judged by the energy of its projection; the best is refined at N.
    const int nc = std::min(n, s.coarse_waypoints);
    std::vector<Path> candidates =
        cb::MultiStartPaths(problem, nc, s.directions);
    const double tol = kCoarseTolFactor * problem.Size();
    Settings coarse = s;
    coarse.function_tolerance = kCoarseFunctionTolerance;
    coarse.initial_radius *= kCoarseRadiusFactor;
    // Screening: a few iterations each; only the most promising finalists
    // are run to convergence (most candidates share a basin, and the ones
    // that wander over a cap or an edge are the slow ones).
    Settings screen = coarse;
    screen.run_iteration_cap = kScreenIterations;
    std::vector<double> screened(candidates.size(),
                                 std::numeric_limits<double>::infinity());
    for (size_t k = 0; k < candidates.size() && !budget->Exhausted(); ++k) {
      const Continuation c = Continue(problem, &candidates[k], screen, tol, 1,
                                      budget, s.initial_weight);
      if (c.status != SolveStatus::kNumericalError) {
        screened[k] = ProjectedEnergy(problem, candidates[k]);
      }
    }
    std::vector<int> order(candidates.size());
    for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return screened[a] < screened[b]; });
    json energies = json::object();
    std::vector<std::pair<double, int>> finalists;  // coarse energy, index
    int chosen = -1;
    double best = std::numeric_limits<double>::infinity();
    // Finalists: the best screened candidates of distinct basins (equal
    // screened energies mean the same basin).
    std::vector<int> picked;
    for (const int k : order) {
      if (static_cast<int>(picked.size()) == kFinalists) break;
      if (!std::isfinite(screened[k])) break;
      if (!picked.empty() &&
          screened[k] <= screened[picked.back()] * (1.0 + kSameBasin)) {
        continue;
      }
      picked.push_back(k);
    }
    // A runner-up that runs into the first finalist's basin stops there.
    const Path* first = nullptr;
    json merged = json::array();
    for (const int k : picked) {
      if (budget->Exhausted()) break;
      const Continuation c = Continue(
          problem, &candidates[k], coarse, tol, kCoarseStages, budget,
          s.initial_weight, nullptr, s.merge_finalists ? first : nullptr);
      if (c.merged) {
        merged.push_back(k);
        continue;
      }
      const double e = c.status == SolveStatus::kNumericalError
                           ? std::numeric_limits<double>::infinity()
                           : ProjectedEnergy(problem, candidates[k]);
      energies[std::to_string(k)] = std::isfinite(e) ? json(e) : json(nullptr);
      if (std::isfinite(e)) finalists.emplace_back(e, k);
      if (e < best) {
        best = e;
        chosen = k;
      }
      if (first == nullptr && std::isfinite(e)) first = &candidates[k];
    }
    json screened_json = json::array();
    for (double e : screened) {
      screened_json.push_back(std::isfinite(e) ? json(e) : json(nullptr));
    }
    if (chosen < 0) chosen = order.empty() ? 0 : order[0];
    details["multistart"] = {
        {"coarse_waypoints", nc},     {"candidates", candidates.size()},
        {"chosen", chosen},           {"screened_energies", screened_json},
        {"merged_finalists", merged}, {"finalist_energies", energies}};
    path = nc == n ? candidates[chosen]
                   : search::ResampleByIndex(candidates[chosen], n);
    // A coarse path cuts corners (a cap's edge, a thin edge) that a fine one
    // cannot, so a second distinct finalist within kRefineMargin is refined
    // at N as well and the two are compared there.
    for (const auto& [e, k] : finalists) {
      if (k != chosen && e > best * (1.0 + kSameBasin) &&
          e <= best * (1.0 + kRefineMargin)) {
        also_refine.push_back(nc == n
                                  ? candidates[k]
                                  : search::ResampleByIndex(candidates[k], n));
      }
    }
  }
  const int coarse_iterations = budget->used();
  also_refine.insert(also_refine.begin(), path);
  // Only the searches re-solve, so only where they run is there anything
  // to reuse.
  SettledResults known_results(problem);
  SettledResults* const reuse =
      s.reuse_settled && n <= CutSearchSettings{}.max_waypoints ? &known_results
                                                                : nullptr;
  Refined best;
  json refined = json::array();
  for (size_t k = 0; k < also_refine.size(); ++k) {
    if (k > 0 && budget->Exhausted()) break;
    Refined r = RefineAtN(problem, s, budget, also_refine[k],
                          also_refine.size() > 1, reuse);
    refined.push_back(std::isfinite(r.energy) ? json(r.energy) : json(nullptr));
    if (k == 0 || (r.c.status != SolveStatus::kNumericalError &&
                   (best.c.status == SolveStatus::kNumericalError ||
                    r.energy < best.energy))) {
      best = std::move(r);
    }
  }
  if (details.contains("multistart")) {
    details["multistart"]["refined_energies"] = refined;
  }
  // Two discrete choices the continuation cannot make (docs/cut_search.md):
  // how many waypoints lie on each side of a jump through the solid or a
  // change of face (the shared local search), and which basin the path is
  // in (the shared discrete program over boundary samples, re-solved from
  // if it finds another one).
  CutSearchResult cuts;
  DiscreteStart discrete;
  bool discrete_won = false;
  json resolved_energies = json::array();
  json detour_energies = json::array();
  bool detour_won = false;
  // Settled: the continuation met its tolerance, or the polish converged
  // on the faces where it crawled.
  const auto settled = [](const Refined& r) {
    return r.c.status != SolveStatus::kNumericalError &&
           (r.c.met_tolerance || (r.polish.accepted && r.polish.converged));
  };
  if (settled(best) && !budget->Exhausted() &&
      n <= CutSearchSettings{}.max_waypoints &&
      (s.cut_search || s.discrete_start || s.detour_start)) {
    Refined trial_result;
    std::vector<Path> solved;  // every re-solve's optimum, for the challengers
    const auto resolve = [&](Path* trial) {
      trial_result = RefineAtN(problem, s, budget, *trial, true, reuse);
      *trial = trial_result.path;
      if (!settled(trial_result)) {
        return std::numeric_limits<double>::infinity();
      }
      solved.push_back(trial_result.path);
      return trial_result.energy;
    };
    const auto exhausted = [&] { return budget->Exhausted(); };
    const auto search = [&](Refined* r) {
      if (!s.cut_search) return;
      const auto accept = [&] { *r = std::move(trial_result); };
      Path start = r->path;
      const CutSearchResult result =
          SearchCuts(problem, CutSearchSettings{}, r->energy, &start, resolve,
                     accept, exhausted);
      cuts.trials += result.trials;
      cuts.accepted += result.accepted;
    };
    // A re-solve from another basin's start: a result within
    // kChallengerSearchMargin of `reference` gets the cut search too, and
    // replaces the best if lower. Returns the re-solve's energy (infinite if
    // it did not settle).
    const auto challenge = [&](Path start, double reference, bool* won) {
      const double e = resolve(&start);
      if (e <= reference * (1.0 + kChallengerSearchMargin)) {
        Refined challenger = std::move(trial_result);
        search(&challenger);
        if (challenger.energy < best.energy * (1.0 - 1e-12)) {
          best = std::move(challenger);
          *won = true;
        }
      }
      return std::isfinite(e) ? json(e) : json(nullptr);
    };
    best.energy = ProjectedEnergy(problem, best.path);
    // Checked on the refined path, before the cut search moves its jump.
    const bool split = s.detour_start && HasSplit(*problem.solid, best.path);
    search(&best);
    if (s.discrete_start && !budget->Exhausted()) {
      Path incumbent = best.path;
      int moved = 0;
      ProjectPath(problem, &incumbent, &moved);
      const std::vector<DiscreteStart> found =
          DiscretePaths(problem, DiscreteStartSettings{}, best.energy);
      discrete = found.front();
      const double incumbent_energy = best.energy;
      for (const DiscreteStart& d : found) {
        if (budget->Exhausted() ||
            !IsChallenger(problem, d, incumbent, solved)) {
          continue;
        }
        resolved_energies.push_back(
            challenge(d.path, incumbent_energy, &discrete_won));
      }
    }
    // The path jumps through the solid: going round on some side may be
    // cheaper, in a basin neither the multi-start nor the sample reached
    // (as Ipopt's first level does for its own split starts).
    if (split) {
      const double incumbent_energy = best.energy;
      for (Path& start : DetourPaths(problem, n)) {
        if (budget->Exhausted()) break;
        detour_energies.push_back(
            challenge(std::move(start), incumbent_energy, &detour_won));
      }
    }
  }
  details["cut_search"] = {{"trials", cuts.trials},
                           {"accepted", cuts.accepted}};
  details["discrete_start"] = {
      {"run", discrete.run},
      {"waypoints", discrete.waypoints},
      {"samples", discrete.samples},
      {"candidates", discrete.candidates},
      {"energy", discrete.run ? json(discrete.energy) : json(nullptr)},
      {"resolved_energies", resolved_energies},
      {"won", discrete_won}};
  details["detour_start"] = {{"energies", detour_energies},
                             {"won", detour_won}};
  path = best.path;
  Continuation& c = best.c;
  const int flips = best.flips;
  details["polish"] = {{"accepted", best.polish.accepted},
                       {"converged", best.polish.converged},
                       {"message", best.polish.message},
                       {"iterations", best.polish.iterations},
                       {"energy_before", best.polish.energy_before},
                       {"energy_after", best.polish.energy_after}};
  // The polish converging on the faces settles a continuation that only
  // ran out of its per-run iterations.
  if (c.status == SolveStatus::kIterationLimit && best.polish.accepted &&
      best.polish.converged && !budget->Exhausted()) {
    c.status = SolveStatus::kConverged;
  }
  int moved = 0;
  const double largest_move =
      s.project ? ProjectPath(problem, &path, &moved) : 0.0;
  double final_violation = 0.0;
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 p = path.row(i).transpose();
    final_violation =
        std::max(final_violation,
                 cb::ViolationProxy(*problem.solid, p, problem.feasibility));
  }
  result.status = c.status;
  if (result.status == SolveStatus::kAcceptable &&
      final_violation > s.feasibility_tol) {
    result.status = SolveStatus::kInfeasible;
  }
  result.waypoints = path;
  result.iterations = budget->used();
  details["mode"] = FeasibilityName(problem.feasibility);
  details["penalty_stages"] = c.stages;
  details["final_weight"] = c.weight;
  details["linear_solver"] = c.linear_solver;
  details["reassignments"] = c.reassignments;
  details["boundary_shifts"] = flips;
  details["settled_reuses"] = known_results.reuses;
  details["coarse_iterations"] = coarse_iterations;
  details["fine_iterations"] = budget->used() - coarse_iterations;
  details["violation_before_projection"] = c.violation;
  details["met_tolerance"] = c.met_tolerance;
  details["projected_waypoints"] = moved;
  details["largest_projection_move"] = largest_move;
  details["last_message"] = c.message;
  return result;
}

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
    candidates.push_back(WarmStart(problem, *request.initial_path));
  } else if (init == "straight") {
    candidates.push_back(StraightPath(problem));
  } else {
    candidates = cb::MultiStartPaths(problem, n, s.directions);
  }
  int chosen = -1;
  double best = std::numeric_limits<double>::infinity();
  ceres::Solver::Summary chosen_summary;
  json energies = json::array();
  for (size_t k = 0; k < candidates.size(); ++k) {
    if (k > 0 && budget->Exhausted()) break;
    PathLeastSquares ls(&candidates[k], &network, &temperatures);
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

}  // namespace

std::vector<OptionSpec> CeresSolver::option_specs() const {
  using T = OptionSpec::Type;
  std::vector<OptionSpec> specs = {
      {"mode",
       T::kString,
       "feasibility",
       {"feasibility", "energy"},
       "feasibility: the problem's outside/on_surface constraint; energy: the "
       "seed's E = E_l + E_c at fixed temperatures"},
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
       "auto: multistart (feasibility) or straight (energy); --init wins"},
      {"multistart_directions",
       T::kInt,
       8,
       {},
       "sideways push-out directions of the coarse multi-start"},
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
      {"reuse_settled",
       T::kBool,
       true,
       {},
       "a run that reaches a settled result's face assignment next to its "
       "path takes that result instead of re-deriving it (docs/ceres.md)"},
      {"merge_finalists",
       T::kBool,
       true,
       {},
       "the multi-start's runner-up stops once it is within 5 % of the "
       "part's size of the first finalist's path (docs/ceres.md)"},
      {"detour_start",
       T::kBool,
       true,
       {},
       "if the solved path jumps through the solid, re-solve from four "
       "detours round the part (docs/cut_search.md)"},
      {"threads", T::kInt, 1, {}, "Ceres threads (1: deterministic)"},
      {"temperature",
       T::kDouble,
       0.05,
       {},
       "energy mode: output temperature T_0"},
      {"face_temperature",
       T::kDouble,
       0.05,
       {},
       "energy mode: Interlayer 2 temperature T_m, every face"},
      {"theta_i",
       T::kDouble,
       nullptr,
       {},
       "energy mode: output threshold (unset: -(M - 1/2))"},
      {"energy_minimizer",
       T::kString,
       "lbfgs",
       {"lbfgs", "levenberg_marquardt", "dogleg"},
       "energy mode: Ceres line-search L-BFGS or a trust region"},
  };
  for (OptionSpec& spec : SharedSearchOptionSpecs()) {
    specs.push_back(std::move(spec));
  }
  return specs;
}

SolveResult CeresSolver::DoSolve(const Problem& problem,
                                 const SolveRequest& request) const {
  Settings s = ReadSettings(request);
  s.initial_radius = kInitialRadiusFactor * problem.Size();
  Budget budget(request.common);
  SolveResult result = s.energy_mode
                           ? SolveEnergy(problem, request, s, &budget)
                           : SolveFeasibility(problem, request, s, &budget);
  result.options = request.options;
  return result;
}

std::unique_ptr<Solver> MakeCeresSolver() {
  return std::make_unique<CeresSolver>();
}

}  // namespace bladepath
