#pragma once

// The Ceres backend's refinement at N as the shared search phase's local
// solver (solvers/search/strategy.h): every re-solve is a full refinement
// (the effort does not change it), reusing the settled results of the
// whole solve.

#include "problems/problem.h"
#include "solvers/ceres/local_solve.h"
#include "solvers/search/local_solver.h"

namespace bladepath::ceres_backend {

// The continuation met its tolerance, or the polish converged on the faces
// where it crawled.
bool Settled(const Refined& r);

class SearchLocal final : public search::LocalSolver {
 public:
  // `reuse` (optional): the settled results re-solves take and add to;
  // `known`: the cache whose reuses are reported.
  SearchLocal(const Problem& problem, const Settings& s, Budget* budget,
              SettledResults* reuse, const SettledResults& known);

  // A refinement's result; its state is the Refined.
  static search::LocalResult ToResult(Refined r);

  search::LocalResult Resolve(const Path& start, search::Effort) override;
  Path OnBoundary(const search::LocalResult& result) const override;
  int settled_reuses() const override { return known_.reuses; }

 private:
  const Problem& problem_;
  const Settings& s_;
  Budget* budget_;
  SettledResults* reuse_;
  const SettledResults& known_;
};

}  // namespace bladepath::ceres_backend
