#pragma once

// The search phase every constrained backend runs after its own first
// stage, written once over a LocalSolver (docs/cut_search.md): the proof
// from the incumbent, the cut search over it and the discrete program's
// challengers.

#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "problems/budget.h"
#include "problems/problem.h"
#include "solvers/search/discrete_program.h"
#include "solvers/search/local_solver.h"
#include "solvers/search/moves.h"
#include "solvers/search/proof_search.h"
#include "solvers/search/starts.h"

namespace bladepath::search {

struct SearchPhaseSettings {
  // Before the heuristic searches, the incumbent's own proof (stop within
  // kCertifiedStop) and then the branch and bound from it (proof_search.h);
  // where either proves the incumbent within its gap of the global optimum,
  // the searches are skipped.
  bool proof_search = true;
  double proof_gap = 1e-6;
  bool cut_search = true;
  bool discrete_start = true;
  // The re-solves a discrete program's path must lie away from, to be
  // worth a re-solve, are taken on the boundary (else as held).
  bool solved_on_boundary = true;
  // The first stage began from a start that already says which way round
  // the part the path goes: the surface grid's shortest path
  // (surface_path.h, a global opinion) or the caller's warm start (the
  // caller's choice). The way-round certificate is not asked then, so it
  // cannot skip the discrete program.
  bool way_round_given = false;
  // The first stage has shown WayRoundSettled (way_round.h) for the
  // incumbent it hands over (Ceres stops at its projected start then), so
  // the phase need not check it again.
  bool way_round_settled = false;
  // The first stage picked its start by screening several at a coarse
  // count (a multistart), which can settle in another basin than the
  // straight line's own: the projected start (ProjectedStart) at N is
  // re-solved as one more challenger, after the other searches, and
  // searched only if it does not come back to the incumbent's energy.
  bool projected_challenger = false;
};

// The settings every backend runs the phase with unless it says otherwise.
SearchPhaseSettings DefaultSearchPhaseSettings();

// SearchPhaseSettings::way_round_given for a first stage begun from the
// start its backend's details name `init`.
bool WayRoundGiven(std::string_view init);

struct SearchPhaseResult {
  bool ran = false;  // false: the incumbent came back untouched
  LocalResult best;  // the incumbent, or the challenger that beat it
  // A robot's unsettled incumbent re-solved from bridge moves: how many,
  // and whether one settled (it then replaced the incumbent).
  int bridge_trials = 0;
  bool bridge_repaired = false;
  CutSearchResult cuts;  // summed over every branch searched
  DiscreteStart discrete;
  nlohmann::json resolved_energies = nlohmann::json::array();
  bool discrete_won = false;
  nlohmann::json projected_energy;  // null: not run or did not settle
  bool projected_won = false;
  int settled_reuses = 0;
  // The incumbent's own proof (certify/result_bound.h, its face assignment's
  // dual bound) closed the gap to kCertifiedStop before any search ran: the
  // phase stopped there. -inf: not tried.
  double certified_bound = -std::numeric_limits<double>::infinity();
  std::string certified_method;  // certify::ResultBound::method
  long certified_nodes = 0;
  bool certified_stop = false;
  ProofSearchResult proof;
};

// The relative gap at which the search phase stops before it starts: the
// incumbent is then proven within it of the global optimum.
inline constexpr double kCertifiedStop = 1e-9;

// A robot's unsettled incumbent first gets up to four re-solves from its
// cuts' bridge moves (CutMoves); the first that settles replaces it.
// Runs the phase if the incumbent is settled, has the problem's waypoint
// count (at most CutSearchSettings::max_waypoints), some search is on, the
// budget is not spent and the incumbent is not proven within
// kCertifiedStop of the global optimum; otherwise returns the incumbent.
// `budget` is polled between re-solves (the solver draws on it).
SearchPhaseResult RunSearchPhase(const Problem& problem, LocalSolver& solver,
                                 const SearchPhaseSettings& settings,
                                 const Budget& budget, LocalResult incumbent);

// The details keys cut_search, discrete_start, projected_start,
// settled_reuses, proof_search and certified_stop, written into `details`.
void WriteSearchDetails(const SearchPhaseResult& r, nlohmann::json* details);

// The phase's proven bound on the global optimum (its early stop's or its
// proof search's, the larger) as the result's lower_bound; Solver::Solve
// keeps it where it is stronger than the one it finds from the waypoints.
void ApplyPhaseBound(const SearchPhaseResult& r, SolveResult* result);

}  // namespace bladepath::search
