#include "solvers/ceres/search_local.h"

#include <algorithm>
#include <limits>
#include <utility>

#include "solvers/search/moves.h"
#include "solvers/search/resample.h"

namespace bladepath::ceres_backend {

bool Settled(const Refined& r) {
  return r.c.status != SolveStatus::kNumericalError &&
         (r.c.met_tolerance || (r.polish.accepted && r.polish.converged));
}

SearchLocal::SearchLocal(const Problem& problem, const Settings& s,
                         Budget* budget)
    : problem_(problem),
      s_(s),
      budget_(budget),
      known_(problem),
      reuse_(s.shared.reuse_settled &&
                     problem.num_waypoints <=
                         search::CutSearchSettings{}.max_waypoints
                 ? &known_
                 : nullptr) {}

search::LocalResult SearchLocal::ToResult(Refined r) {
  search::LocalResult out;
  out.path = r.path;
  out.settled = Settled(r);
  if (out.settled) out.energy = r.energy;
  out.state = std::move(r);
  return out;
}

search::LocalResult SearchLocal::Resolve(const Path& start) {
  return ToResult(RefineAtN(problem_, s_, budget_, start, true, reuse_));
}

Path SearchLocal::OnBoundary(const search::LocalResult& result) const {
  return ProjectedPath(problem_, result.path);
}

Continuation SearchLocal::Coarse(Path* path, bool screen,
                                 const Path* merge_with) {
  // A looser tolerance and a smaller first trust region than at N.
  Settings coarse = s_;
  coarse.function_tolerance = kCoarseFunctionTolerance;
  coarse.initial_radius *= kCoarseRadiusFactor;
  if (screen) coarse.run_iteration_cap = kScreenIterations;
  const int used = budget_->used();
  const Continuation c =
      Continue(problem_, path, coarse, kCoarseTolFactor * problem_.Size(),
               screen ? 1 : kCoarseStages, budget_, s_.initial_weight, nullptr,
               s_.merge_finalists ? merge_with : nullptr);
  coarse_iterations_ += budget_->used() - used;
  return c;
}

search::LocalResult SearchLocal::SolveAt(const Path& start, bool* stop) {
  *stop = false;
  if (start.rows() == problem_.num_waypoints) return Resolve(start);
  // Tightened at the coarse count first: at N a continuation from a chord
  // or a grid path crawls.
  Refined r;
  r.path = start;
  r.c = Coarse(&r.path, false, nullptr);
  return ToResult(std::move(r));
}

search::LocalResult SearchLocal::RefineTo(const search::LocalResult& coarse,
                                          int n, bool* stop) {
  *stop = false;
  return Resolve(coarse.path.rows() == n
                     ? coarse.path
                     : search::ResampleByIndex(coarse.path, n));
}

std::vector<int> SearchLocal::LevelCounts(int n) const {
  const int nc = SurfacePathCount(n);
  return nc < n ? std::vector<int>{nc, n} : std::vector<int>{n};
}

int SearchLocal::SurfacePathCount(int n) const {
  return std::min(n, s_.coarse_waypoints);
}

double SearchLocal::Screen(Path* candidate) {
  const Continuation c = Coarse(candidate, true, nullptr);
  return c.status == SolveStatus::kNumericalError
             ? std::numeric_limits<double>::infinity()
             : ProjectedEnergy(problem_, *candidate);
}

search::Tightened SearchLocal::Tighten(Path* candidate,
                                       const Path* merge_with) {
  const Continuation c = Coarse(candidate, false, merge_with);
  search::Tightened t;
  t.merged = c.merged;
  if (!c.merged && c.status != SolveStatus::kNumericalError) {
    t.energy = ProjectedEnergy(problem_, *candidate);
  }
  return t;
}

double SearchLocal::Energy(const search::LocalResult& r) const {
  return std::any_cast<const Refined&>(r.state).energy;
}

bool SearchLocal::Failed(const search::LocalResult& r) const {
  return std::any_cast<const Refined&>(r.state).c.status ==
         SolveStatus::kNumericalError;
}

void SearchLocal::Finish(search::LocalResult chosen, SolveResult* result) {
  Refined best = std::any_cast<Refined&&>(std::move(chosen.state));
  nlohmann::json& details = result->details;
  const int n = problem_.num_waypoints;
  Path path = best.path;
  Continuation& c = best.c;
  details["polish"] = {{"accepted", best.polish.accepted},
                       {"converged", best.polish.converged},
                       {"message", best.polish.message},
                       {"iterations", best.polish.iterations},
                       {"energy_before", best.polish.energy_before},
                       {"energy_after", best.polish.energy_after}};
  // The polish converging on the faces settles a continuation that only
  // ran out of its per-run iterations.
  if (c.status == SolveStatus::kIterationLimit && best.polish.accepted &&
      best.polish.converged && !budget_->Exhausted()) {
    c.status = SolveStatus::kConverged;
  }
  int moved = 0;
  const double largest_move =
      s_.project ? ProjectPath(problem_, &path, &moved) : 0.0;
  double final_violation = 0.0;
  for (int i = 1; i + 1 < n; ++i) {
    const Vec3 p = path.row(i).transpose();
    final_violation =
        std::max(final_violation,
                 ViolationProxy(*problem_.solid, p, problem_.feasibility));
  }
  result->status = c.status;
  if (result->status == SolveStatus::kAcceptable &&
      final_violation > s_.feasibility_tol) {
    result->status = SolveStatus::kInfeasible;
  }
  result->waypoints = path;
  result->iterations = budget_->used();
  details["mode"] = FeasibilityName(problem_.feasibility);
  details["penalty_stages"] = c.stages;
  details["final_weight"] = c.weight;
  details["linear_solver"] = c.linear_solver;
  details["reassignments"] = c.reassignments;
  details["boundary_shifts"] = best.flips;
  details["coarse_iterations"] = coarse_iterations_;
  details["fine_iterations"] = budget_->used() - coarse_iterations_;
  details["violation_before_projection"] = c.violation;
  details["met_tolerance"] = c.met_tolerance;
  details["projected_waypoints"] = moved;
  details["largest_projection_move"] = largest_move;
  details["last_message"] = c.message;
}

}  // namespace bladepath::ceres_backend
