#include "solvers/search/global_strategy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "problems/certify/branch_bound.h"
#include "problems/metrics.h"
#include "problems/robot_metrics.h"
#include "solvers/search/options.h"

namespace bladepath::search {
namespace {

// How far above the branch and bound's path (relative) a polished path may
// end and still replace it: rounding in the two energies, far below the
// proof's gap.
constexpr double kPolishRounding = 1e-10;

// The branch and bound's effort under search.strategy=auto, in dual-ascent
// Newton steps (a count, so results do not depend on the machine): about 3
// times the most any of the cross-check's 480 cambered segments of seeds
// 1-12 uses (1749, Ceres), as in the proof search (proof_search.h). A proof
// that does not close within it ends time_limit with the bound it reached;
// the path is still the local solver's (docs/certify/strategies.md).
constexpr long kAutoNewtonSteps = 5000;

// Feasible by the shared metrics, a robot's limits included, as
// Solver::Solve will judge it.
bool Feasible(const Problem& problem, const Path& path) {
  if (path.rows() != problem.num_waypoints || !path.allFinite()) return false;
  Metrics m = ComputeMetrics(*problem.solid, path);
  if (problem.robot) {
    m.robot = ComputeRobotMetrics(*problem.solid, *problem.robot, path);
  }
  return ConstraintViolation(problem, m).empty();
}

class GlobalStrategySolver final : public Solver {
 public:
  explicit GlobalStrategySolver(std::unique_ptr<Solver> backend)
      : backend_(std::move(backend)) {}
  std::string name() const override { return backend_->name(); }
  std::vector<OptionSpec> option_specs() const override {
    return backend_->option_specs();
  }
  Capabilities capabilities() const override {
    return backend_->capabilities();
  }
  nlohmann::json ResolveOptions(
      const std::map<std::string, std::string>& raw) const override {
    return backend_->ResolveOptions(raw);
  }

 private:
  SolveResult DoSolve(const Problem& problem,
                      const SolveRequest& request) const override {
    const std::string strategy = request.options.value("search.strategy", "");
    if (strategy != "global" &&
        !(strategy == "auto" && GlobalByDefault(problem))) {
      return InnerSolve(*backend_, problem, request);
    }
    const double gap = SearchGap(request.options, kGlobalStrategyGap);
    const auto t0 = std::chrono::steady_clock::now();
    SolveRequest local = request;
    local.options["search.strategy"] = "none";
    SolveResult best = InnerSolve(*backend_, problem, local);

    certify::BranchBoundOptions bb;
    bb.tol = gap;
    bb.polish = false;  // the local solver polishes the proof's path
    if (strategy == "auto") bb.max_newton_steps = kAutoNewtonSteps;
    if (std::isfinite(request.common.max_time_s)) {
      const double spent =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
              .count();
      bb.max_time_s = std::max(0.0, request.common.max_time_s - spent);
    }
    const bool incumbent = Feasible(problem, best.waypoints);
    if (incumbent) bb.incumbent = best.waypoints;
    const certify::BranchBoundResult proof =
        certify::BranchAndBound(problem, bb);

    // The branch and bound's best path, polished by the local solver, if
    // it beats the incumbent: the proof found another basin.
    const double energy = incumbent ? PathEnergy(best.waypoints)
                                    : std::numeric_limits<double>::infinity();
    int polished = 0;
    // The polish draws on what the first solve left of max_iterations.
    const int cap = request.common.max_iterations;
    const int used = std::max(best.iterations, 0);
    const bool better = proof.best_path.rows() == problem.num_waypoints &&
                        proof.upper_bound < energy;
    if (better && cap >= 0 && used >= cap) {
      best.waypoints = proof.best_path;
      best.status = SolveStatus::kIterationLimit;
    } else if (better) {
      if (cap >= 0) local.common.max_iterations = cap - used;
      local.initial_path = proof.best_path;
      SolveResult r = InnerSolve(*backend_, problem, local);
      polished = 1;
      // A polish that ends at the proof's energy up to rounding keeps the
      // local solver's word (its tolerance met) for the path.
      if (Feasible(problem, r.waypoints) &&
          PathEnergy(r.waypoints) <=
              proof.upper_bound * (1.0 + kPolishRounding)) {
        r.iterations = used + std::max(r.iterations, 0);
        best = std::move(r);
      } else {
        // The proof's own path is feasible: keep it, with the local
        // solver's word that it did not improve on it.
        best.waypoints = proof.best_path;
        best.status = SolveStatus::kAcceptable;
        best.iterations = used + std::max(r.iterations, 0);
      }
    }
    // Solver::Solve keeps this bound unless its own, from the returned
    // path, is stronger; the proof's record stays in details either way.
    best.lower_bound = proof.lower_bound;
    best.lower_bound_method = "global_branch_and_bound";
    nlohmann::json& record = best.details["search_global"];
    record = {{"status", certify::CertifyStatusName(proof.status)},
              {"lower_bound", proof.lower_bound},
              {"nodes", proof.nodes},
              {"polished", polished}};
    if (!proof.reason.empty()) record["reason"] = proof.reason;
    best.details["lower_bound"] = {{"method", best.lower_bound_method},
                                   {"nodes", proof.nodes}};
    return best;
  }

  std::unique_ptr<Solver> backend_;
};

}  // namespace

bool GlobalByDefault(const Problem& problem) {
  return problem.solid->type() == "cambered_segment" && !problem.robot;
}

std::unique_ptr<Solver> WithGlobalStrategy(std::unique_ptr<Solver> backend) {
  return std::make_unique<GlobalStrategySolver>(std::move(backend));
}

}  // namespace bladepath::search
