#pragma once

// The Ceres backend as search::Solve's backend (solvers/search/backend.h):
// a coarse solve is a short penalty continuation, a solve at N the full
// refinement (RefineAtN; the effort does not change it), reusing the
// settled results of the whole solve; the finish projects onto the
// boundary.

#include <vector>

#include "problems/problem.h"
#include "solvers/ceres/local_solve.h"
#include "solvers/search/backend.h"

namespace bladepath::ceres_backend {

// The continuation met its tolerance, or the polish converged on the faces
// where it crawled.
bool Settled(const Refined& r);

class SearchLocal final : public search::Backend {
 public:
  SearchLocal(const Problem& problem, const Settings& s, Budget* budget);

  // A refinement's result; its state is the Refined.
  static search::LocalResult ToResult(Refined r);

  search::LocalResult Resolve(const Path& start) override;
  Path OnBoundary(const search::LocalResult& result) const override;
  int settled_reuses() const override { return known_.reuses; }

  search::LocalResult SolveAt(const Path& start, bool* stop) override;
  search::LocalResult RefineTo(const search::LocalResult& coarse, int n,
                               bool* stop) override;
  std::vector<int> LevelCounts(int n) const override;
  int SurfacePathCount(int n) const override;
  double Screen(Path* candidate) override;
  search::Tightened Tighten(Path* candidate, const Path* merge_with) override;
  double Energy(const search::LocalResult& r) const override;
  bool Failed(const search::LocalResult& r) const override;
  void Finish(search::LocalResult best, SolveResult* result) override;

 private:
  // A coarse continuation of `path` (`screen`: a few iterations only).
  Continuation Coarse(Path* path, bool screen, const Path* merge_with);

  const Problem& problem_;
  const Settings& s_;
  Budget* budget_;
  SettledResults known_;
  // Only the searches re-solve, so only where they run is there anything
  // to reuse.
  SettledResults* reuse_;
  int coarse_iterations_ = 0;
};

}  // namespace bladepath::ceres_backend
