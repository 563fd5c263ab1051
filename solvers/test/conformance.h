#pragma once
// What the conformance suites (tests/solver_conformance*_test.cc) ask of
// each registered backend: its role, feasibility as the project states it,
// and a one-line account of a result for failure messages. Header-only so
// that any tests/*_test.cc can include it.

#include <algorithm>
#include <map>
#include <optional>
#include <string>

#include "problems/problem.h"
#include "problems/solver.h"

namespace bladepath::testing {

// What an optimiser is asked to reach: no waypoint deeper than this inside
// (outside), or farther than this from the boundary (on_surface). Stricter
// than kFeasibilityTolerance (problems/metrics.h), which sets the status.
inline constexpr double kFeasibleTol = 1e-9;

// What is asked of a backend.
enum class Role {
  kOptimiser,  // reaches the optimum of every example
  kHeuristic,  // the seed's NN/SA flow: not expected to reach optima
  kBaseline,   // returns the seed's straight initial path (eq. 15)
  // The seed's energy E_l + E_c at fixed temperatures, minimised: a soft
  // penalty, so waypoints may end inside, and the status it reports says
  // only that the minimisation ended (ceres_energy; docs/ceres.md).
  kPenalty,
};

// The role of a registered backend; none for a name the suite does not know
// (a new backend must be given one).
inline std::optional<Role> RoleOf(const std::string& backend) {
  static const std::map<std::string, Role> kRoles = {
      {"ceres", Role::kOptimiser},      {"ipopt", Role::kOptimiser},
      {"ceres_energy", Role::kPenalty}, {"nn_sa", Role::kHeuristic},
      {"straight", Role::kBaseline},    {"tiny", Role::kOptimiser},
  };
  const auto it = kRoles.find(backend);
  if (it == kRoles.end()) return std::nullopt;
  return it->second;
}

inline bool OnSurface(const Problem& p) {
  return p.feasibility == Feasibility::kOnSurface;
}

inline bool Feasible(const Problem& p, const SolveResult& r) {
  return r.metrics.max_penetration <= kFeasibleTol &&
         (!OnSurface(p) || r.metrics.max_surface_gap <= kFeasibleTol);
}

// The solver's own status: details.solver_status where Solver::Solve
// overrode it from the shared metrics, else the status.
inline SolveStatus OwnStatus(const SolveResult& r) {
  return r.details.contains("solver_status")
             ? StatusFromName(r.details.at("solver_status"))
             : r.status;
}

// Whether the solver refuses the problem by its capabilities.
inline bool Refuses(const Solver& solver, const Problem& p) {
  const std::vector<Feasibility> f = solver.capabilities().feasibility;
  return std::find(f.begin(), f.end(), p.feasibility) == f.end();
}

inline std::string Describe(const SolveResult& r) {
  return std::string("status ") + StatusName(r.status) + " (own " +
         StatusName(OwnStatus(r)) + ")" +
         ", E = " + std::to_string(r.metrics.energy) +
         ", penetration = " + std::to_string(r.metrics.max_penetration) +
         ", surface gap = " + std::to_string(r.metrics.max_surface_gap) +
         ", iterations = " + std::to_string(r.iterations);
}

}  // namespace bladepath::testing
