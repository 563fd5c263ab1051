#include "solvers/ipopt/search_local.h"

#include <any>
#include <utility>

#include "problems/metrics.h"

namespace bladepath::ipopt {

SearchLocal::SearchLocal(Ipopt::IpoptApplication& app, const Problem& problem,
                         const SolveSettings& settings, search::Budget* budget,
                         int* total_rounds)
    : app_(app),
      problem_(problem),
      settings_(settings),
      budget_(budget),
      total_rounds_(total_rounds),
      known_(problem) {}

Path SearchLocal::Polished(Path path, const FaceAssignment& faces) const {
  PolishPath(*problem_.solid, problem_.feasibility, faces, &path);
  return path;
}

search::LocalResult SearchLocal::Incumbent(const Path& path,
                                           const FaceAssignment& faces,
                                           SolveStatus status,
                                           const RunOutcome& last,
                                           bool stable) {
  LevelOutcome outcome;
  outcome.status = status;
  outcome.last = last;
  outcome.stable = stable;
  known_.Add(faces, path, {faces, path, outcome});
  SearchState state{faces, status, last, stable, Polished(path, faces)};
  search::LocalResult r;
  r.path = path;
  r.energy = PathEnergy(state.polished);
  r.state = std::move(state);
  return r;
}

search::LocalResult SearchLocal::Resolve(const Path& start,
                                         search::Effort effort) {
  search::LocalResult r;
  r.path = start;
  SearchState state;
  state.faces = AssignFromPath(*problem_.solid, r.path, problem_.feasibility);
  const int cap =
      effort == search::Effort::kDetour ? kDetourStartCap : kTrialCap;
  const LevelOutcome o =
      SolveLevel(app_, problem_, settings_, budget_, &r.path, &state.faces, cap,
                 settings_.shared.reuse_settled ? &known_ : nullptr);
  *total_rounds_ += o.rounds;
  state.status = o.status;
  state.last = o.last;
  state.stable = o.stable;
  r.settled = IsSuccess(o.status) && o.stable;
  if (r.settled) {
    if (!o.reused) known_.Add(state.faces, r.path, {state.faces, r.path, o});
    state.polished = Polished(r.path, state.faces);
    r.energy = PathEnergy(state.polished);
  }
  r.state = std::move(state);
  return r;
}

Path SearchLocal::OnBoundary(const search::LocalResult& result) const {
  const SearchState& state = std::any_cast<const SearchState&>(result.state);
  if (state.polished.rows() == result.path.rows()) return state.polished;
  return Polished(result.path, state.faces);
}

}  // namespace bladepath::ipopt
