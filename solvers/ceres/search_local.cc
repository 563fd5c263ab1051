#include "solvers/ceres/search_local.h"

#include <utility>

namespace bladepath::ceres_backend {

bool Settled(const Refined& r) {
  return r.c.status != SolveStatus::kNumericalError &&
         (r.c.met_tolerance || (r.polish.accepted && r.polish.converged));
}

SearchLocal::SearchLocal(const Problem& problem, const Settings& s,
                         Budget* budget, SettledResults* reuse,
                         const SettledResults& known)
    : problem_(problem), s_(s), budget_(budget), reuse_(reuse), known_(known) {}

search::LocalResult SearchLocal::ToResult(Refined r) {
  search::LocalResult out;
  out.path = r.path;
  out.settled = Settled(r);
  if (out.settled) out.energy = r.energy;
  out.state = std::move(r);
  return out;
}

search::LocalResult SearchLocal::Resolve(const Path& start, search::Effort) {
  return ToResult(RefineAtN(problem_, s_, budget_, start, true, reuse_));
}

Path SearchLocal::OnBoundary(const search::LocalResult& result) const {
  return ProjectedPath(problem_, result.path);
}

}  // namespace bladepath::ceres_backend
