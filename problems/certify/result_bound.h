#pragma once

#include <optional>
#include <string>

#include "problems/problem.h"

namespace bladepath::certify {

// A lower bound on a problem's global optimum found from one result's
// waypoints: what Solver::Solve reports beside the shared metrics, for
// every solver. Always sound; how tight depends on the method it reached.
struct ResultBound {
  double lower_bound = 0.0;
  // "assignment_dual": the dual bound of the path's own face assignment,
  // every other face at every waypoint excluded by its Cauchy-Schwarz ball;
  // "branch_and_bound": a node-limited branch and bound (branch_bound.h)
  // with the path as incumbent; "straight_line": |g - s|^2 / n, which holds
  // for any solid (a face that is not a quadric, or a large N).
  std::string method;
  std::string reason;  // why a weaker method, if one was used
  long nodes = 0;      // dual bounds computed
};

struct ResultBoundOptions {
  // The branch and bound stops after this many nodes, never on time, so
  // the bound is reproducible.
  long max_nodes = 64;
  // Free waypoint counts above which the branch and bound, and then the
  // dual ascent, are not tried (matrix-free above 400 rows, but its 100
  // Newton steps took 38 s on extra/tip-N10000); above the second the
  // path's own KKT multipliers are still verified (O(N)) and count where
  // they are tight.
  int max_free_branch = 60;
  int max_free_dual = 400;
};

// Solver::Solve keeps a bound the shared search proved where it lies within
// this of the path's energy (relative), and proves the result's own
// otherwise; the result bound's branch and bound closes to it too.
inline constexpr double kSettledGap = 1e-9;

ResultBound BoundFromPath(const Problem& problem, const Path& path,
                          const ResultBoundOptions& options = {});

}  // namespace bladepath::certify
