// The ipopt backend's solve: search::Solve over its outer face-assignment
// loop (search_local.h; docs/ipopt.md).

#include "solvers/ipopt/ipopt_solver.h"

#include <memory>

#include "solvers/ipopt/search_local.h"
#include "solvers/registry.h"
#include "solvers/search/solve.h"

namespace bladepath {

SolveResult IpoptSolver::DoSolve(const Problem& problem,
                                 const SolveRequest& request) const {
  const ipopt::Clock::time_point t0 = ipopt::Clock::now();
  // Own settings, then the Ipopt pass-through (every key not our own).
  SolveRequest resolved = request;
  if (request.options.empty() || !request.options.contains("init")) {
    resolved.options = ResolveOptions({});
    resolved.options.update(request.options);
  }
  const ipopt::SolveSettings s =
      ipopt::ReadSolveSettings(problem, resolved.options, request.common);
  search::Budget budget(request.common, t0);
  ipopt::SearchLocal backend(problem, s, &budget, t0);
  return search::Solve(problem, resolved, backend,
                       {search::FirstStage::kLevels}, budget);
}

std::unique_ptr<Solver> MakeIpoptSolver() {
  return std::make_unique<IpoptSolver>();
}

}  // namespace bladepath
