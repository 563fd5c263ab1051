#pragma once

// The tiny backend's local solve (docs/tiny.md): for a fixed set of held
// waypoints, the path energy as one small dense least-squares problem on
// ceres::TinySolver, each held waypoint moving on its face as a graph over
// its tangent plane (no penalty, so no weight to continue); active-set
// rounds then hold waypoints that end inside and release those the path
// pulls off their face. It is search::Solve's backend as well.

#include <string>
#include <vector>

#include "problems/budget.h"
#include "problems/problem.h"
#include "problems/solver.h"
#include "solvers/search/backend.h"
#include "solvers/search/face_assignment.h"

namespace bladepath::tiny {

struct LocalSettings {
  int run_iterations = 50;  // TinySolver iterations per run
  int max_rounds = 20;      // active-set rounds per local solve
  // Move each boundary between consecutive held waypoints on different
  // faces by one waypoint either way after the rounds (a search move: off
  // when the local solver runs alone).
  bool shift_boundaries = true;
};

// One local solve as it ended; the state each search::LocalResult carries.
struct LocalRun {
  Path path;  // feasible: held waypoints on their faces, none inside
  search::FaceAssignment faces;
  SolveStatus status = SolveStatus::kNumericalError;
  // The last round changed no hold after a run that met its tolerances.
  bool settled = false;
  // A face answered NaN or inf where the solve asked it: numerical_error.
  bool non_finite = false;
  int rounds = 0;
  int runs = 0;             // TinySolver solves
  int shifts = 0;           // boundary shifts kept
  std::string termination;  // of the last run
};

// From `start` (the problem's ends set at either end of its rows): waypoints
// inside the solid or on its boundary start held on their nearest face.
// Draws on `budget`.
LocalRun SolveLocal(const Problem& problem, const LocalSettings& s,
                    search::Budget* budget, const Path& start);

// The local solve as search::Solve's backend: every solve is at the count
// of its start (one level), the multistart's screening and tightening are
// whole local solves, the finish adds the last run's details.
class SearchLocal final : public search::Backend {
 public:
  SearchLocal(const Problem& problem, const LocalSettings& s,
              search::Budget* budget)
      : problem_(problem), s_(s), budget_(budget) {}

  search::LocalResult Resolve(const Path& start) override;
  // The path is kept on the boundary (held) or outside (released) already.
  Path OnBoundary(const search::LocalResult& result) const override {
    return result.path;
  }
  int settled_reuses() const override { return 0; }

  search::LocalResult SolveAt(const Path& start, bool* stop) override;
  search::LocalResult RefineTo(const search::LocalResult& coarse, int n,
                               bool* stop) override;
  std::vector<int> LevelCounts(int n) const override { return {n}; }
  int SurfacePathCount(int n) const override { return n; }
  double Screen(Path* candidate) override;
  search::Tightened Tighten(Path* candidate, const Path* merge_with) override;
  double Energy(const search::LocalResult& r) const override;
  bool Failed(const search::LocalResult& r) const override;
  void Finish(search::LocalResult best, SolveResult* result) override;

 private:
  const Problem& problem_;
  LocalSettings s_;
  search::Budget* budget_;
  // Some solve met a face answering NaN or inf.
  bool non_finite_ = false;
};

}  // namespace bladepath::tiny
