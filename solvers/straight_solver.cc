// Solver `straight`: the seed's initial path (eq. 15), unchanged. A baseline
// and an end-to-end check of the pipeline.
#include "solvers/registry.h"

namespace bladepath {
namespace {

std::vector<OptionSpec> NoOptions() { return {}; }

SolveResult SolveStraight(const Problem& problem, const SolveRequest& request) {
  SolveResult result;
  result.waypoints =
      request.initial_path ? *request.initial_path : StraightLinePath(problem);
  result.iterations = 0;
  // Nothing is optimised: the status says whether the path is feasible.
  result.status = SolveStatus::kConverged;
  for (Eigen::Index i = 0; i < result.waypoints.rows(); ++i) {
    if (problem.solid->Inside(result.waypoints.row(i).transpose())) {
      result.status = SolveStatus::kInfeasible;
    }
  }
  result.details["note"] = "initial path of eq. 15, not optimised";
  return result;
}

}  // namespace

std::unique_ptr<Solver> MakeStraightSolver() {
  return MakeFunctionSolver("straight", NoOptions, SolveStraight);
}

}  // namespace bladepath
