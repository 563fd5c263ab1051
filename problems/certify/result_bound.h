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
  // with the path as incumbent; "polar": on a circular cylinder, where the
  // path's own dual leaves a gap above 1e-12, the polar bound by cases
  // (polar_cases.h);
  // "straight_line": |g - s|^2 / n, which holds for any solid (a face that
  // is not a quadric, or a large N).
  std::string method;
  std::string reason;  // why a weaker method, if one was used
  long nodes = 0;      // dual bounds computed
};

struct ResultBoundOptions {
  // The branch and bound stops after this many nodes, never on time, so
  // the bound is reproducible.
  long max_nodes = 64;
  // Free waypoint counts above which the branch and bound, and then the
  // full dual ascent, are not tried (matrix-free above 400 rows, but its
  // 100 Newton steps took 38 s on extra/tip-N10000). Above the second the
  // path's own KKT multipliers are verified (O(N)); where they prove less
  // than the path's energy times (1 - large_gap) and the path is feasible,
  // an ascent of at most large_newton steps stops at that target (or once
  // it is out of reach), as the branch and bound's ascent at a chain's end
  // does. 1e-6 is what the reports call a certified optimum (and certify's
  // default tolerance): on extra/tip-N10000 it takes 3 steps (gap 8.7e-9),
  // a target of 1e-9 took 9 (gap 7.9e-12) at three times the cost.
  int max_free_branch = 60;
  int max_free_dual = 400;
  double large_gap = 1e-6;
  int large_newton = 10;
};

// Solver::Solve keeps a bound the shared search proved where it lies within
// this of the path's energy (relative), and proves the result's own
// otherwise; the result bound's branch and bound closes to it too.
inline constexpr double kSettledGap = 1e-9;

ResultBound BoundFromPath(const Problem& problem, const Path& path,
                          const ResultBoundOptions& options = {});

}  // namespace bladepath::certify
