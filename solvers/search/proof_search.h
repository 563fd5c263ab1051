#pragma once

// The search phase's proof: the branch and bound over face assignments
// (problems/certify/branch_bound.h) run from the incumbent, its best path
// polished by the backend's local solver. Where it proves the incumbent
// within the gap of the global optimum, the heuristic searches that
// follow in the phase are not needed.

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "problems/budget.h"
#include "problems/problem.h"
#include "solvers/search/local_solver.h"

namespace bladepath::search {

struct ProofSearchResult {
  bool run = false;
  std::string status;  // certify::CertifyStatusName, "" if not run
  std::string reason;  // why not certified, if not
  double lower_bound = -std::numeric_limits<double>::infinity();
  long nodes = 0;
  bool won = false;  // the polished proof path replaced the incumbent
  // The incumbent (after `won`) is within the gap of lower_bound.
  bool certified = false;
};

// The proof's limits: counts, not time, so that results do not depend on
// the machine. The cambered bench sections and the cross-check's middle
// segments certify in at most 2000 Newton steps (about 20 ms); a cone whose
// gap spatial branching closes slowly reaches them (about 50 ms) and falls
// back to the heuristic searches.
inline constexpr long kProofMaxNodes = 3000;
inline constexpr long kProofMaxNewtonSteps = 5000;

// Runs the proof on a settled `best` of the problem's waypoint count and
// replaces `best` by the polished proof path if that settles lower.
ProofSearchResult RunProofSearch(const Problem& problem, LocalSolver& solver,
                                 const Budget& budget, double gap,
                                 LocalResult* best);

nlohmann::json ProofSearchDetails(const ProofSearchResult& r);

}  // namespace bladepath::search
