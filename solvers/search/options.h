#pragma once

// The shared search options (declared by SharedSearchOptionSpecs), read
// once for every backend that runs the shared strategy.

#include <nlohmann/json.hpp>
#include <string>

#include "problems/certify/result_bound.h"
#include "solvers/search/first_stage.h"
#include "solvers/search/strategy.h"

namespace bladepath::search {

// Whether `search.strategy` is "none": the local solver alone, from the
// straight line of eq. 15 (or --init).
bool LocalSolverAlone(const nlohmann::json& options);

// A boolean search option of a backend (a shared key or one of its own
// search moves): as set, and off whenever the local solver runs alone.
bool SearchOptionOn(const nlohmann::json& options, const std::string& key);

// The shared options a backend's local solver and first stage read (the
// search phase's own are SearchPhaseSettings).
struct SharedOptions {
  bool reuse_settled = true;  // take a settled result a run arrives at
  bool surface_path = true;   // start from ShortestSurfacePath where it runs
};
SharedOptions ReadSharedOptions(const nlohmann::json& options);

// search.first_stage: `fallback` (the backend's own) for auto, else the
// stage it names; InputError naming the key for any other value.
FirstStage ReadFirstStage(const nlohmann::json& options, FirstStage fallback);

// The search phase's settings from a backend's resolved options: the
// defaults, with proof, gap, cut_search and discrete_start as set (the
// searches off when the local solver runs alone).
SearchPhaseSettings ReadSearchPhaseSettings(const nlohmann::json& options);

// The branch and bound's gaps under search.gap = 0 (automatic). The global
// strategy proves to the gap at which Solver::Solve keeps a search's bound
// without proving the result's own (problems/solver.cc), so its proof is
// not repeated; the proof search closes to 1e-6, where measured on the
// seed-1 cones a tighter gap spends its budget for no better energy.
inline constexpr double kGlobalStrategyGap = certify::kSettledGap;
inline constexpr double kProofSearchGap = 1e-6;

// search.gap as set, or `automatic` for 0; InputError naming the key
// outside [0, 1).
double SearchGap(const nlohmann::json& options, double automatic);

// Throws InputError naming `field` if `key` (search.<option>) is a shared
// search option that no longer exists, with what covers it; else returns.
void RejectRemovedSearchOption(const std::string& key,
                               const std::string& field);

}  // namespace bladepath::search
