// The ceres backend: the path problem as nonlinear least squares with the
// feasibility constraint as a continued penalty (docs/ceres.md), solved by
// search::Solve over its refinement (search_local.h); its default first
// stage is the coarse multistart.

#include "solvers/ceres/local_solve.h"
#include "solvers/ceres/search_local.h"
#include "solvers/registry.h"
#include "solvers/search/solve.h"

namespace bladepath {
namespace ceres_backend {
namespace {

SolveResult SolveCeres(const Problem& problem, const SolveRequest& request) {
  Settings s = ReadSettings(request, false);
  s.initial_radius = kInitialRadiusFactor * problem.Size();
  Budget budget(request.common);
  SearchLocal backend(problem, s, &budget);
  SolveResult result =
      search::Solve(problem, request, backend,
                    {search::FirstStage::kMultistart, s.directions}, budget);
  result.options = request.options;
  return result;
}

}  // namespace
}  // namespace ceres_backend

std::unique_ptr<Solver> MakeCeresSolver() {
  return MakeFunctionSolver("ceres", ceres_backend::CeresOptionSpecs,
                            ceres_backend::SolveCeres);
}

}  // namespace bladepath
