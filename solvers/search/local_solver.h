#pragma once

// What the shared search phase (strategy.h) asks of a backend: re-solve from
// a start path and put a result on the boundary. The backend keeps its own
// solve state (face assignment, last run, caches) inside each result, so the
// strategy compares and keeps results without knowing what they hold.

#include <any>
#include <limits>

#include "problems/types.h"

namespace bladepath::search {

// One local optimum, as a backend's re-solve left it.
struct LocalResult {
  // The path as the backend holds it (not necessarily on the boundary); a
  // cut search move starts from here.
  Path path;
  // The energy of OnBoundary(*this) if settled, else +inf.
  double energy = std::numeric_limits<double>::infinity();
  // The re-solve reached a local optimum the backend stands by (its
  // tolerance met, its face assignment stable). Only a settled result can
  // replace the incumbent.
  bool settled = false;
  // The backend's own state of the solve that gave `path` (e.g. its face
  // assignment and last run), handed back unchanged.
  std::any state;
};

class LocalSolver {
 public:
  virtual ~LocalSolver() = default;

  // A re-solve from `start` (same waypoint count as the problem). Draws on
  // the solve's shared budget.
  virtual LocalResult Resolve(const Path& start) = 0;

  // `result`'s path on the boundary (the backend's final projection or
  // polish): what its energy and the distances between basins refer to.
  virtual Path OnBoundary(const LocalResult& result) const = 0;

  // Re-solves that ended on a result the backend had settled before.
  virtual int settled_reuses() const = 0;
};

}  // namespace bladepath::search
