#pragma once

// The Ceres backend's local solve, shared by its files (not part of the
// public API): settings, the path's least-squares problem, the penalty
// continuation, face-boundary shifts, the manifold polish and the
// refinement of one start at full N.

#include <ceres/ceres.h>

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nn_sa/penalty_network.h"
#include "problems/budget.h"
#include "problems/metrics.h"
#include "problems/problem.h"
#include "problems/solver.h"
#include "solvers/ceres/ceres_internal.h"
#include "solvers/ceres/cost_functions.h"
#include "solvers/ceres/row_prepass.h"
#include "solvers/constraints/face.h"
#include "solvers/constraints/robot_sets.h"
#include "solvers/search/options.h"
#include "solvers/search/settled_cache.h"

namespace bladepath::ceres_backend {

using search::Budget;

inline constexpr int kRunIterationCap =
    500;  // per Ceres run, when no budget is set
// Energy mode: the sigmoid plateaus make progress slow but steady; stop on
// stationarity (gradient), not on a stalled cost.
inline constexpr int kEnergyRunIterationCap = 5000;
inline constexpr double kEnergyFunctionTolerance = 1e-16;
// The coarse multi-start only ranks basins: one stage, loose tolerances.
inline constexpr double kCoarseTolFactor = 1e-4;  // violation tolerance x size
inline constexpr int kCoarseStages = 1;
// Per multi-start candidate: enough to rank the finalists (docs/ceres.md).
inline constexpr int kScreenIterations = 4;
inline constexpr int kPolishIterations = 2000;
inline constexpr int kPolishRounds = 3;
inline constexpr int kPolishAfterIterations = 100;
inline constexpr double kPolishGradientTol =
    1e-9;  // x max |2P_i - P_i-1 - P_i+1|
// The polish replaces the continuation's path only if it is clearly lower
// (otherwise the continuation's, more stationary, path is kept).
inline constexpr double kPolishGain = 1e-10;
inline constexpr double kCoarseFunctionTolerance = 1e-8;
// First trust-region radius (m) x size: a step that far along a curved face
// is already poorly modelled by its linearisation.
inline constexpr double kInitialRadiusFactor = 0.05;
// The coarse multi-start's runs start from push-outs of the straight line,
// whose first Gauss-Newton steps overshoot. Dogleg measures its radius in the
// norm scaled by sqrt(diag J^T J), which max_lm_diagonal caps at 1e-3, so the
// radius above admits far longer steps than it says, and a run at full size
// spends its first iterations on rejected steps while the radius shrinks
// (docs/ceres.md). A hundredth of it at the coarse level avoids most of
// them; a smaller factor, or the same one at full size, leaves some stages
// crawling to their iteration cap.
inline constexpr double kCoarseRadiusFactor = 0.01;
inline constexpr double kSwitchRatio = 0.5;  // hysteresis of face re-assignment
inline constexpr int kMaxShiftPasses = 50;   // face-boundary local search
inline constexpr double kShiftGain =
    1e-8;  // relative energy drop to keep a shift
inline constexpr double kShiftFunctionTolerance = 1e-10;
inline constexpr int kShiftIterations = 20;  // per boundary-shift trial
// Active waypoints pulled in from further outside than this x tol are
// released (their constraint does not bind).
inline constexpr double kReleaseFactor = 0.1;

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
  bool merge_finalists = true;
  search::SharedOptions
      shared;  // (the search phase's: ReadSearchPhaseSettings)
  // Face-boundary shifts after the continuation (a search move: off when
  // search.strategy is none).
  bool shift_boundaries = true;
  int threads = 1;
  double temperature = 0.0;
  double face_temperature = 0.0;
  std::optional<double> theta_i;
  std::string energy_minimizer;
  double function_tolerance = 0.0;
  double initial_radius = 1.0;  // metres
  int run_iteration_cap = kRunIterationCap;
};

// The options of a ceres or ceres_energy run; throws InputError naming the
// field.
Settings ReadSettings(const SolveRequest& request, bool energy_mode);
// linear_solver, dense_max_waypoints, init and multistart_directions, as
// both Ceres solvers declare them; the docs of the last two say what auto
// and the multi-start mean for each.
std::vector<OptionSpec> SharedCeresOptionSpecs(
    const std::string& init_doc, const std::string& directions_doc);
// The ceres solver's option specs, the shared search's included.
std::vector<OptionSpec> CeresOptionSpecs();

// ceres_energy: E_c's sigmoids make Gauss-Newton a poor model, so
// line-search L-BFGS is the default (docs/ceres.md has the iterations).
void SetEnergyMinimizer(const std::string& name,
                        ceres::Solver::Options* options);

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
      : prepass_(path),
        problem_(ProblemOptions(
            constraints::RowsOnWorkers(problem) ? &prepass_ : nullptr)) {
    AddWaypoints(path);
    const int n = static_cast<int>(path->rows());
    // Every waypoint starts active on its nearest face: the inactive hinge
    // gives Gauss-Newton no curvature, and waypoints of a fresh path that
    // are not held get released after the first stage.
    state_.faces.assign(n, {0, true});
    for (int i = 1; i + 1 < n; ++i) {
      const Vec3 p = path->row(i).transpose();
      state_.faces[i].face = AssignFace(*problem.solid, p, problem.feasibility);
    }
    // The face set's rows per waypoint, then the robot's sets (none without
    // a robot), all read by one cost under one weight.
    face_ = std::make_shared<constraints::FaceSet>(
        *problem.solid, problem.feasibility, state_.faces);
    AddRows(*face_, false, path);
    sets_ = constraints::RobotSets(problem, *path);
    for (const auto& set : sets_) AddRows(*set, true, path);
  }

  // Energy mode: segments plus sqrt(C_i) per free waypoint.
  PathLeastSquares(Path* path, const nn_sa::PenaltyNetwork* network,
                   const nn_sa::Temperatures* temperatures)
      : prepass_(path), problem_(ProblemOptions(nullptr)) {
    AddWaypoints(path);
    const int n = static_cast<int>(path->rows());
    for (int i = 1; i + 1 < n; ++i) {
      costs_.push_back(
          std::make_unique<NetworkPenaltyCost>(network, temperatures));
      problem_.AddResidualBlock(costs_.back().get(), nullptr, Block(path, i));
    }
  }

  // The face rows follow state().faces from the next Run on.
  PenaltyState& state() { return state_; }
  const constraints::ConstraintList& sets() const { return sets_; }

  // `stop` (optional) is polled after every iteration, with the path's
  // blocks up to date.
  ceres::Solver::Summary Run(const Settings& s, int num_waypoints,
                             Budget* budget,
                             ceres::IterationCallback* stop = nullptr) {
    ceres::Solver::Options options;
    options.linear_solver_type = ChooseLinearSolver(
        s.linear_solver, num_waypoints, s.dense_max_waypoints);
    options.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    // Eigen for dense: small systems, no BLAS thread pool (LAPACK through
    // OpenBLAS has a large first-call cost, docs/ceres.md).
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
    if (face_ != nullptr) face_->Assign(state_.faces);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem_, &summary);
    // summary.iterations holds iteration 0 (the start) as well.
    budget->Add(std::max(0, static_cast<int>(summary.iterations.size()) - 1));
    return summary;
  }

 private:
  static ceres::Problem::Options ProblemOptions(RowPrepass* prepass) {
    ceres::Problem::Options o;
    o.evaluation_callback = prepass;
    o.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    // The blocks are built here, distinct and sized correctly, so Ceres's
    // per-block checks, whose cost grows with N, find nothing
    // (docs/ceres.md).
    o.disable_all_safety_checks = true;
    return o;
  }
  static double* Block(Path* path, int i) { return path->data() + 3 * i; }

  // A residual block per run of consecutive rows that read the same
  // waypoints (on_surface: a waypoint's faces).
  void AddRows(const constraints::ConstraintSet& set, bool robot, Path* path) {
    for (int r = 0; r < set.num_rows();) {
      const int first = set.first_waypoint(r);
      int end = r + 1;
      while (end < set.num_rows() && set.first_waypoint(end) == first) ++end;
      auto cost =
          std::make_unique<ConstraintRowCost>(&set, r, end - r, &state_, robot);
      prepass_.Add(cost.get());
      costs_.push_back(std::move(cost));
      std::vector<double*> blocks;
      for (int u = 0; u < set.span(); ++u) {
        blocks.push_back(Block(path, first + u));
      }
      problem_.AddResidualBlock(costs_.back().get(), nullptr, blocks);
      r = end;
    }
  }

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

  // Cost functions and the prepass outlive problem_ (members are destroyed
  // in reverse).
  RowPrepass prepass_;
  SegmentCost segment_;
  std::shared_ptr<constraints::FaceSet> face_;  // null in energy mode
  constraints::ConstraintList sets_;
  std::vector<std::unique_ptr<ceres::CostFunction>> costs_;
  PenaltyState state_;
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
  PenaltyState state;    // final weight, faces and activity
  bool merged = false;   // stopped within reach of `merge_with`
  bool settled = false;  // stopped in a settled result's state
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
using StateProbe = std::function<bool(const PenaltyState&, const Path&)>;
Continuation Continue(const Problem& problem, Path* path, const Settings& s,
                      double tol, int max_stages, Budget* budget,
                      double initial_weight,
                      const PenaltyState* start = nullptr,
                      const Path* merge_with = nullptr,
                      const StateProbe* settled = nullptr);

// The exact last step: inside waypoints (outside mode) or all waypoints
// (on_surface) onto the nearest boundary point. Returns the largest move.
double ProjectPath(const Problem& problem, Path* path, int* moved);
// `path` after ProjectPath; ProjectedEnergy is its energy.
Path ProjectedPath(const Problem& problem, Path path);
double ProjectedEnergy(const Problem& problem, Path path);

// Face assignment is a combinatorial choice the continuation only improves
// locally (a waypoint keeps its face unless another is clearly better).
// Where consecutive held waypoints change face, try moving the boundary by
// one waypoint either way; keep a move if the projected energy drops.
struct ShiftOutcome {
  int flips = 0;
  // The last pass found no shift that lowers the energy of `searched`.
  bool complete = false;
  PenaltyState searched;
};

// `settled(state, path)`: whether that assignment next to that path is a
// settled result's (whose shifts were already searched). If it is, the
// search stops there and leaves `path` and `c` for the caller to replace.
ShiftOutcome ShiftFaceBoundaries(
    const Problem& problem, const Settings& s, Budget* budget, Path* path,
    Continuation* c,
    const std::function<bool(const PenaltyState&, const Path&)>& settled);

// What the manifold polish did.
struct Polish {
  bool accepted = false;
  bool converged = false;  // Ceres reported CONVERGENCE
  std::string message;
  int iterations = 0;
  double energy_before = 0.0;
  double energy_after = 0.0;
};

// Free waypoints that the polish moves inside are held on their nearest
// face and the polish is repeated (a few rounds at most).
Polish PolishOnFaces(const Problem& problem, PenaltyState state,
                     const Settings& s, Budget* budget, Path* path);

// One start refined at full N: continuation, boundary shifts, polish.
struct Refined {
  Path path;
  Continuation c;
  int flips = 0;
  Polish polish;
  double energy = std::numeric_limits<double>::infinity();
};

bool SameAssignment(const PenaltyState& a, const PenaltyState& b);

// The results one solve has settled, each under the states (assignment and
// path) it is known to follow from: the one its boundary shifts could not
// improve, and the one its continuation ended in. The cut search's trials
// mostly lead back to the incumbent.
using SettledResults = search::SettledCache<Refined>;

// The settled result reached from `state` next to `path`, or null.
const Refined* FindSettled(const SettledResults& settled,
                           const PenaltyState& state, const Path& path);

// need_energy: compare with another start (costs a full projection).
// `settled` (optional): results to reuse, and to add this one to.
Refined RefineAtN(const Problem& problem, const Settings& s, Budget* budget,
                  const Path& start, bool need_energy,
                  SettledResults* settled = nullptr);

}  // namespace bladepath::ceres_backend
