#pragma once

// The Ipopt backend as the shared search phase's local solver
// (solvers/search/strategy.h): a re-solve is the outer face-assignment loop
// at N from the start's own assignment, capped per effort, reusing the
// results it has settled.

#include <coin/IpIpoptApplication.hpp>

#include "problems/problem.h"
#include "solvers/ipopt/ipopt_local.h"
#include "solvers/search/local_solver.h"

namespace bladepath::ipopt {

// What a search::LocalResult of this backend carries.
struct SearchState {
  FaceAssignment faces;
  SolveStatus status = SolveStatus::kNumericalError;  // of the solve
  RunOutcome last;
  bool stable = false;
  Path polished;  // the path polished on `faces` (OnBoundary)
};

class SearchLocal final : public search::LocalSolver {
 public:
  // `total_rounds` (not null) gets every re-solve's assignment rounds.
  SearchLocal(Ipopt::IpoptApplication& app, const Problem& problem,
              const SolveSettings& settings, search::Budget* budget,
              int* total_rounds);

  // The first stage's result, known to the cache (trials that lead back to
  // it take it); `settled` is left to the caller.
  search::LocalResult Incumbent(const Path& path, const FaceAssignment& faces,
                                SolveStatus status, const RunOutcome& last,
                                bool stable);

  search::LocalResult Resolve(const Path& start,
                              search::Effort effort) override;
  Path OnBoundary(const search::LocalResult& result) const override;
  int settled_reuses() const override { return known_.reuses; }

 private:
  Path Polished(Path path, const FaceAssignment& faces) const;

  Ipopt::IpoptApplication& app_;
  const Problem& problem_;
  const SolveSettings& settings_;
  search::Budget* budget_;
  int* total_rounds_;
  KnownResults known_;
};

}  // namespace bladepath::ipopt
