#pragma once

// The first stages search::Solve can run before the search phase, each over
// a backend's solves (backend.h); search.first_stage picks one
// (ReadFirstStage in options.h), `auto` the backend's own default.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/budget.h"
#include "problems/problem.h"
#include "solvers/search/backend.h"

namespace bladepath::search {

enum class FirstStage {
  kLevels,      // the projected start at the coarsest count, level by level
  kMultistart,  // push-outs screened at the coarse count, finalists at N
  kProjected,   // the projected start solved at N
};

struct FirstStageResult {
  LocalResult incumbent;
  std::string init;   // the start, as the details name it
  bool stop = false;  // a limit or a failure ended the last solve
  bool way_round_settled = false;
  bool projected_challenger = false;
  nlohmann::json multistart;  // the multistart's log; null: none
};

// `start` (at counts.front() waypoints) solved there, then at each further
// count while no solve stops.
FirstStageResult RunLevels(Backend& backend, const Path& start,
                           const std::vector<int>& counts,
                           const std::string& init);

FirstStageResult RunFirstStage(const Problem& problem, Backend& backend,
                               FirstStage stage, int directions,
                               const Budget& budget);

}  // namespace bladepath::search
