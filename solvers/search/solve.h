#pragma once

// The whole solve of a backend that runs the shared search: its start (a
// warm start, the straight line, the surface grid's shortest path or a
// first stage), the search phase over its local solver and its finish, with
// the details every such backend writes (docs/architecture.md).

#include "problems/budget.h"
#include "problems/problem.h"
#include "problems/solver.h"
#include "solvers/search/backend.h"
#include "solvers/search/first_stage.h"

namespace bladepath::search {

struct BackendDefaults {
  FirstStage first_stage = FirstStage::kLevels;  // search.first_stage=auto
  // The multistart's sideways push-out directions (Ceres's default where
  // the backend has no option for it).
  int directions = 8;
};

// `budget` is the one the backend's solves draw on.
SolveResult Solve(const Problem& problem, const SolveRequest& request,
                  Backend& backend, const BackendDefaults& defaults,
                  const Budget& budget);

}  // namespace bladepath::search
