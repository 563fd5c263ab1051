#include <algorithm>
#include <cmath>
#include <utility>

#include "solvers/ceres/local_solve.h"

namespace bladepath::ceres_backend {

Continuation Continue(const Problem& problem, Path* path, const Settings& s,
                      double tol, int max_stages, Budget* budget,
                      double initial_weight, const PenaltyState* start,
                      const Path* merge_with, const StateProbe* settled) {
  const int n = static_cast<int>(path->rows());
  const int used_before = budget->used();
  if (budget->Exhausted()) {  // before building a problem that cannot run
    Continuation out;
    out.status = MapTermination(ceres::NO_CONVERGENCE, budget->TimeExhausted());
    if (start != nullptr) out.state = *start;
    return out;
  }
  const double build_start = budget->Elapsed();
  PathLeastSquares ls(problem, path);
  // A Ceres run costs at least about what building its problem did (both
  // scale with N, and a run cannot stop inside its first iteration): do not
  // start one that the time budget cannot cover.
  const double build_cost = budget->Elapsed() - build_start;
  PenaltyState& state = ls.state();
  if (start != nullptr) {
    state.faces = start->faces;
  }
  Continuation out;
  std::unique_ptr<NearPathStop> merge;
  if (merge_with != nullptr) {
    merge = std::make_unique<NearPathStop>(
        path, merge_with, search::kAnotherBasinDistance * problem.Size());
  }
  double weight = initial_weight;
  // A continuation of several stages with robot rows runs its first stage
  // without them: from a fresh (interpolated) path the waypoints slide far
  // along the surface, and every footprint that moves is screened again
  // (FootSet). Where that path keeps the rows to `tol`, they come in at the
  // same weight for the stages that follow, from a path that barely moves;
  // where it does not (the rows' optimum lies elsewhere, e.g. across a
  // forbidden footprint), the stage is undone and the rows solved from the
  // given path as without it.
  bool rows_off = !ls.sets().empty() && max_stages > 1;
  state.robot_rows = !rows_off;
  const int stages = max_stages + (rows_off ? 1 : 0);
  const Path given = rows_off ? *path : Path();
  const search::FaceAssignment given_faces = state.faces;
  const auto end_rows_off = [&](bool undo) {
    rows_off = false;
    state.robot_rows = true;
    if (!undo) return;
    path->noalias() = given;  // in place: Ceres's blocks point into it
    state.faces = given_faces;
    for (const auto& set : ls.sets()) set->Update(*path);
  };
  for (int stage = 0; stage < stages; ++stage) {
    if (budget->Exhausted() || budget->RemainingTime() < build_cost) {
      out.status = MapTermination(
          ceres::NO_CONVERGENCE,
          budget->TimeExhausted() || budget->RemainingTime() < build_cost);
      break;
    }
    state.sqrt_weight = std::sqrt(weight);
    out.weight = weight;
    const ceres::Solver::Summary summary =
        ls.Run(s, n, budget, rows_off ? nullptr : merge.get());
    ++out.stages;
    if (!rows_off && merge != nullptr && merge->reached()) {
      out.merged = true;
      out.status = SolveStatus::kConverged;
      break;
    }
    out.message = summary.message;
    out.linear_solver =
        ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
    if (summary.termination_type == ceres::FAILURE ||
        summary.termination_type == ceres::USER_FAILURE) {
      if (rows_off) {  // solved with the rows from the given path instead
        end_rows_off(true);
        continue;
      }
      out.status = SolveStatus::kNumericalError;
      break;
    }
    int changes = 0;
    double violation = 0.0;
    for (int i = 1; i + 1 < n; ++i) {
      const Vec3 p = path->row(i).transpose();
      const std::vector<double> v =
          FaceViolations(*problem.solid, p, problem.feasibility);
      const int best =
          static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
      if (best != state.faces[i].face &&
          v[best] < kSwitchRatio * v[state.faces[i].face]) {
        state.faces[i].face = best;
        ++changes;
      }
      if (problem.feasibility == Feasibility::kOutside) {
        const double phi =
            SignedDistanceEstimate(problem.solid->face(state.faces[i].face), p);
        if (state.faces[i].held && phi < -kReleaseFactor * tol) {
          state.faces[i].held = false;
          ++changes;
        } else if (!state.faces[i].held && phi > 0.0) {
          state.faces[i].held = true;
          ++changes;
        }
      }
      violation = std::max(violation, v[best]);
    }
    // The robot's rows count as the faces do (RowDistance, metres), and
    // their choices (clearance faces) follow the path as the faces do.
    double row_violation = 0.0;
    for (const auto& set : ls.sets()) {
      changes += set->Update(*path);
      for (int r = 0; r < set->num_rows(); ++r) {
        row_violation = std::max(row_violation, RowDistance(*set, r, *path));
      }
    }
    violation = std::max(violation, row_violation);
    if (rows_off) {  // no verdict on a path the rows did not see
      end_rows_off(row_violation > tol);
      continue;
    }
    out.violation = violation;
    out.reassignments += changes;
    if (settled != nullptr && summary.termination_type == ceres::CONVERGENCE &&
        budget->used() - used_before <= kPolishAfterIterations &&
        (*settled)(state, *path)) {
      out.settled = true;
      out.status = SolveStatus::kConverged;
      break;
    }
    if (summary.termination_type == ceres::NO_CONVERGENCE) {
      out.status =
          MapTermination(ceres::NO_CONVERGENCE, budget->TimeExhausted());
      break;
    }
    if (changes == 0 && violation <= tol) {
      out.met_tolerance = true;
      out.status = SolveStatus::kConverged;
      break;
    }
    if (violation > tol) {
      if (weight >= s.max_weight) break;  // cannot tighten further
      const double factor = std::clamp(2.0 * violation / tol, 10.0, 1e6);
      weight = std::min(s.max_weight, weight * factor);
    }
  }
  state.robot_rows = true;
  out.state = state;
  return out;
}

double ProjectPath(const Problem& problem, Path* path, int* moved) {
  double largest = 0.0;
  *moved = 0;
  for (int i = 1; i + 1 < path->rows(); ++i) {
    const Vec3 p = path->row(i).transpose();
    const Vec3 q = problem.feasibility == Feasibility::kOutside
                       ? problem.solid->ProjectOutside(p)
                       : problem.solid->ProjectOntoBoundary(p);
    const double d = (q - p).norm();
    if (d > 0.0) {
      ++*moved;
      largest = std::max(largest, d);
      path->row(i) = q.transpose();
    }
  }
  return largest;
}

Path ProjectedPath(const Problem& problem, Path path) {
  int moved = 0;
  ProjectPath(problem, &path, &moved);
  return path;
}

double ProjectedEnergy(const Problem& problem, Path path) {
  return PathEnergy(ProjectedPath(problem, std::move(path)));
}

ShiftOutcome ShiftFaceBoundaries(
    const Problem& problem, const Settings& s, Budget* budget, Path* path,
    Continuation* c,
    const std::function<bool(const PenaltyState&, const Path&)>& settled) {
  ShiftOutcome out;
  if (!c->met_tolerance || budget->Exhausted()) return out;
  const int n = static_cast<int>(path->rows());
  // Trials are one loose stage each; the accepted assignment is then solved
  // to full precision. The gain threshold is far above a trial's error.
  Settings loose = s;
  loose.function_tolerance = kShiftFunctionTolerance;
  loose.run_iteration_cap = kShiftIterations;
  const double loose_tol = kCoarseTolFactor * problem.Size();
  double best = ProjectedEnergy(problem, *path);
  PenaltyState state = c->state;
  Path best_path = *path;
  int flips = 0;
  for (int pass = 0; pass < kMaxShiftPasses; ++pass) {
    bool improved = false;
    if (budget->Exhausted()) break;
    for (int i = 1; i + 2 < n && !budget->Exhausted(); ++i) {
      if (state.faces[i].face == state.faces[i + 1].face ||
          !state.faces[i].held || !state.faces[i + 1].held) {
        continue;
      }
      for (int side = 0; side < 2; ++side) {
        PenaltyState trial = state;
        if (side == 0) {
          trial.faces[i].face = trial.faces[i + 1].face;
        } else {
          trial.faces[i + 1].face = trial.faces[i].face;
        }
        Path candidate = best_path;
        const Continuation t = Continue(problem, &candidate, loose, loose_tol,
                                        1, budget, s.initial_weight, &trial);
        if (t.status == SolveStatus::kNumericalError) continue;
        const double e = ProjectedEnergy(problem, candidate);
        if (e < best * (1.0 - kShiftGain)) {
          state = t.state;
          best_path = candidate;
          best = e;
          improved = true;
          ++flips;
          break;
        }
      }
      if (improved && settled(state, best_path)) {
        out.flips = flips;
        return out;
      }
    }
    if (!improved) {
      out.complete = !budget->Exhausted();
      break;
    }
  }
  out.flips = flips;
  out.searched = state;
  if (flips == 0) return out;
  const int stages = c->stages, reassignments = c->reassignments;
  *path = best_path;
  *c = Continue(problem, path, s, s.feasibility_tol, s.max_stages, budget,
                s.initial_weight, &state);
  c->stages += stages;
  c->reassignments += reassignments;
  return out;
}

}  // namespace bladepath::ceres_backend
