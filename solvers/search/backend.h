#pragma once

// What search::Solve (solve.h) asks of a backend: the search phase's local
// solver, plus the solves its first stages are made of and the finish that
// turns the chosen result into the backend's SolveResult.

#include <limits>
#include <vector>

#include "problems/solver.h"
#include "solvers/search/local_solver.h"

namespace bladepath::search {

// A coarse candidate's run in the multistart (first_stage.h).
struct Tightened {
  double energy = std::numeric_limits<double>::infinity();  // inf: failed
  bool merged = false;  // stopped in the first finalist's basin
};

class Backend : public LocalSolver {
 public:
  // The first stage's solve of `start` at its own waypoint count, uncapped.
  // `*stop`: a limit or a failure ended it (no further levels).
  virtual LocalResult SolveAt(const Path& start, bool* stop) = 0;
  // `coarse` (a SolveAt result, or a bare coarse path) put at `n` waypoints
  // and solved there.
  virtual LocalResult RefineTo(const LocalResult& coarse, int n,
                               bool* stop) = 0;
  // The waypoint counts of the levels first stage from coarse to N, and
  // the count a surface-grid start is solved at first.
  virtual std::vector<int> LevelCounts(int n) const = 0;
  virtual int SurfacePathCount(int n) const = 0;
  // The multistart's screening (a few iterations) and tightening (to the
  // coarse tolerance, stopped in `merge_with`'s basin if given) of a
  // candidate at the coarse count, each judged by the projection's energy.
  virtual double Screen(Path* candidate) = 0;
  virtual Tightened Tighten(Path* candidate, const Path* merge_with) = 0;
  // A result's energy as the backend compares starts (settled or not) and
  // whether its solve broke down.
  virtual double Energy(const LocalResult& r) const = 0;
  virtual bool Failed(const LocalResult& r) const = 0;
  // The chosen result at N as the backend returns it: its final polish or
  // projection, status, waypoints and own details.
  virtual void Finish(LocalResult best, SolveResult* result) = 0;
};

}  // namespace bladepath::search
