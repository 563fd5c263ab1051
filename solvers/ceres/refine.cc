#include "solvers/ceres/local_solve.h"

namespace bladepath::ceres_backend {

bool SameAssignment(const PenaltyState& a, const PenaltyState& b) {
  return search::SameAssignment(a.faces, b.faces);
}

const Refined* FindSettled(const SettledResults& settled,
                           const PenaltyState& state, const Path& path) {
  return settled.Find(state.faces, path.middleRows(1, path.rows() - 2));
}

Refined RefineAtN(const Problem& problem, const Settings& s, Budget* budget,
                  const Path& start, bool need_energy,
                  SettledResults* settled) {
  Refined r;
  r.path = start;
  const int used = budget->used();
  // A stage that lands in a settled result's state ends the run there: the
  // rest of the continuation would lead to that result.
  const Refined* known = nullptr;
  const StateProbe reached = [&](const PenaltyState& state, const Path& path) {
    known = FindSettled(*settled, state, path);
    return known != nullptr;
  };
  r.c = Continue(problem, &r.path, s, s.feasibility_tol, s.max_stages, budget,
                 s.initial_weight, nullptr, nullptr,
                 settled != nullptr ? &reached : nullptr);
  const int continuation_iterations = budget->used() - used;
  // Polish only where Gauss-Newton crawled: an iteration limit, or many
  // iterations for the continuation (the boundary shifts' trials do not
  // count: they are many short runs, not a crawl).
  const bool crawled = r.c.status == SolveStatus::kIterationLimit ||
                       continuation_iterations > kPolishAfterIterations;
  // A run that would polish does not reuse (the settled results did not).
  const bool reuse = settled != nullptr && !(s.polish && crawled);
  const auto find = [&](const PenaltyState& state, const Path& path) {
    return reuse ? FindSettled(*settled, state, path) : nullptr;
  };
  if (!r.c.settled && r.c.met_tolerance) known = find(r.c.state, r.path);
  const PenaltyState continued = r.c.state;
  const Path continued_path = r.path;
  ShiftOutcome shifts;
  if (known == nullptr && s.shift_boundaries) {
    shifts =
        ShiftFaceBoundaries(problem, s, budget, &r.path, &r.c,
                            [&](const PenaltyState& state, const Path& path) {
                              known = find(state, path);
                              return known != nullptr;
                            });
  }
  if (known != nullptr) {
    ++settled->reuses;
    return *known;
  }
  r.flips = shifts.flips;
  // The shifts end with a full continuation from the assignment they
  // accepted, which can crawl too.
  const bool crawled_after_shifts =
      crawled || r.c.status == SolveStatus::kIterationLimit;
  if (s.polish && crawled_after_shifts && !budget->Exhausted()) {
    r.polish = PolishOnFaces(problem, r.c.state, s, budget, &r.path);
  }
  if (need_energy || settled != nullptr) {
    r.energy = ProjectedEnergy(problem, r.path);
  }
  // Reusable only if the shifts were searched from the assignment the
  // result ends with, and nothing after them (the polish) ran.
  if (settled != nullptr && shifts.complete && r.polish.iterations == 0 &&
      r.c.met_tolerance && SameAssignment(shifts.searched, r.c.state)) {
    std::vector<std::pair<search::FaceAssignment, Path>> keys = {
        {r.c.state.faces, r.path}};
    if (shifts.flips > 0) keys.emplace_back(continued.faces, continued_path);
    settled->Add(keys, r);
  }
  return r;
}

}  // namespace bladepath::ceres_backend
