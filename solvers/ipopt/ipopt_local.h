#pragma once

// The Ipopt backend's local solve, shared by its files (not part of the
// public API): option handling, the settings of one solve and the outer
// face-assignment loop at one waypoint count.

#include <chrono>
#include <coin/IpIpoptApplication.hpp>
#include <limits>
#include <string>
#include <vector>

#include "problems/budget.h"
#include "problems/problem.h"
#include "problems/solver.h"
#include "solvers/ipopt/face_assignment.h"
#include "solvers/search/options.h"
#include "solvers/search/settled_cache.h"

namespace bladepath::ipopt {

using Clock = std::chrono::steady_clock;

inline constexpr double kDefaultTol = 1e-10;
// RunOutcome::code before any Ipopt run (a limit hit first).
inline constexpr int kNotRun = 1000;
// Ipopt 3.11's own max_iter, for a run without a cap.
inline constexpr int kIpoptDefaultMaxIter = 3000;
// Ipopt iterations allowed to each exploratory re-solve (the searches'
// trials).
inline constexpr int kTrialCap = 60;

// Ipopt's tol is absolute. Below about sqrt(eps E) the energy cannot resolve
// a Newton step's decrease and the line search stalls, so the default is
// lifted to a multiple of that floor, with E_ref = |goal - start|^2 / (N - 1)
// (the straight line's energy, a lower bound). A gradient error g costs
// about n^2 g^2 / (8 L^2) of relative energy: < 1e-10 at the floor.
double DefaultTol(const Problem& problem);

// Ipopt's registered options, built once per thread.
Ipopt::SmartPtr<Ipopt::RegisteredOptions> Registry();
// bladepath's own keys (option_specs); everything else under ipopt.* goes
// to Ipopt.
bool IsOwnKey(const std::string& key);
// Ipopt settings bladepath changes from Ipopt's defaults (all overridable).
nlohmann::json DefaultIpoptOptions();
// Types a raw --set value as Ipopt declares the option; InputError(field).
nlohmann::json TypeIpoptOption(const std::string& key, const std::string& raw,
                               const std::string& field);

// The ipopt options (IpoptSolver::option_specs) a solve reads; the search
// phase's own come from search::ReadSearchPhaseSettings.
struct SolveSettings {
  std::string init = "surface";  // or "straight"
  int coarse_waypoints = 0;      // first level; 0: at N only
  int refine_ratio = 8;          // waypoints, level to level
  int max_rounds = 20;           // face re-assignments per level
  bool polish = true;            // onto the faces after the last solve
  search::SharedOptions shared;
  nlohmann::json ipopt = nlohmann::json::object();  // typed Ipopt options
  double tol = kDefaultTol;
};

struct RunOutcome {
  int code = kNotRun;
  int iterations = 0;
  double kkt_error = std::numeric_limits<double>::quiet_NaN();
  double constraint_violation = std::numeric_limits<double>::quiet_NaN();
  double dual_infeasibility = std::numeric_limits<double>::quiet_NaN();
  double complementarity = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> lambda;
  bool arrived = false;  // stopped where PathTnlp's arrival test said
};

// One IpoptApplication per DoSolve, reused by every run.
Ipopt::SmartPtr<Ipopt::IpoptApplication> MakeApplication(
    const SolveSettings& settings);

// Waypoint counts from coarse to fine, ending at n.
std::vector<int> Levels(int n, int coarse, int ratio);

// Outer face-assignment loop at one waypoint count: solve, re-assign, until
// the assignment is stable (or a limit or an Ipopt failure stops it).
struct LevelOutcome {
  SolveStatus status = SolveStatus::kConverged;
  int rounds = 0;
  int iterations = 0;
  bool stable = false;
  bool stop = false;   // a limit or a failure: no further levels
  int edge_moves = 0;  // rounds that ImproveAcrossEdges started
  RunOutcome last;
  bool reused = false;  // ended on a known result (KnownResults)
};

// A settled result as a search trial takes it: the assignment and path its
// last Ipopt run ended with, and how the level ended.
struct SettledLevel {
  FaceAssignment faces;
  Path path;
  LevelOutcome outcome;
};
using KnownResults = search::SettledCache<SettledLevel>;

// `known` (optional): settled results a run may arrive at (KnownResults).
LevelOutcome SolveLevel(Ipopt::IpoptApplication& app, const Problem& problem,
                        const SolveSettings& s, search::Budget* total,
                        Path* path, FaceAssignment* faces, int cap = -1,
                        KnownResults* known = nullptr);

nlohmann::json LevelLog(int waypoints, const LevelOutcome& o);

}  // namespace bladepath::ipopt
