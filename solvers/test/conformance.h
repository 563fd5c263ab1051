#pragma once
// What the conformance suites (tests/solver_conformance*_test.cc) ask of
// each registered backend: its role, feasibility as the project states it,
// and a one-line account of a result for failure messages. Header-only so
// that any tests/*_test.cc can include it.

#include <map>
#include <optional>
#include <string>

#include "problems/problem.h"
#include "problems/solver.h"

namespace bladepath::testing {

// Feasibility as the project states it: no waypoint deeper than this inside
// (outside), or farther than this from the boundary (on_surface).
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
      {"straight", Role::kBaseline},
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

inline std::string Describe(const SolveResult& r) {
  return std::string("status ") + StatusName(r.status) +
         ", E = " + std::to_string(r.metrics.energy) +
         ", penetration = " + std::to_string(r.metrics.max_penetration) +
         ", surface gap = " + std::to_string(r.metrics.max_surface_gap) +
         ", iterations = " + std::to_string(r.iterations);
}

}  // namespace bladepath::testing
