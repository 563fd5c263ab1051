#pragma once

// A global second opinion both constrained backends share. The path energy
// is a chain, sum_i |P_{i+1} - P_i|^2, and feasibility is per waypoint, so
// over a finite set of feasible candidate points the best path is a dynamic
// program (Viterbi): exact over that set, whatever the solid's shape. The
// candidates are boundary points on lines across the part and the straight
// line's own points where they are feasible. Its result lies in the basin of
// the global optimum unless the sample is too coarse to tell two basins apart;
// the backend then re-solves from it (docs/cut_search.md).

#include <vector>

#include "problems/problem.h"

namespace bladepath {

struct DiscreteStartSettings {
  int lines_per_waypoint = 2;  // sampling planes along the chord, per segment
  int directions = 24;         // lines per plane (two boundary points each)
  int max_waypoints = 200;     // above this the search is not run
  int max_candidates = 600;    // per waypoint, thinned evenly beyond this
  // Candidates for waypoint i must allow a path with energy up to
  // bound x (1 + margin); see DiscretePath.
  double margin = 0.02;
};

struct DiscreteStart {
  bool run = false;     // false: not run (too many waypoints, no samples)
  int samples = 0;      // boundary points sampled
  int candidates = 0;   // candidate points kept over all waypoints
  double energy = 0.0;  // of `path` (the sample path itself)
  Path path;            // N x 3, feasible: every point is a candidate
};

// Boundary points of the solid where lines in planes across the chord enter
// and leave it. Quadric faces only (an empty sample otherwise).
std::vector<Vec3> SampleBoundary(const Problem& problem,
                                 const DiscreteStartSettings& s);

// The minimum-energy path whose free waypoints are candidates. Waypoint i
// of a path with energy <= E lies within the ball about the straight line's
// point c_i of radius^2 (E - |G - S|^2 / n) i (n - i) / n, so only those
// candidates are kept, with E = bound x (1 + margin). The incumbent's own
// waypoints are not candidates: the search is meant to look elsewhere.
DiscreteStart DiscretePath(const Problem& problem,
                           const DiscreteStartSettings& s, double bound);

// Worth a re-solve: the discrete path is lower than the incumbent (with
// energy `energy`, by more than 1e-9 relative), or lies in another basin
// (a waypoint more than 5 % of the part's size away) within the margin.
bool IsChallenger(const Problem& problem, const DiscreteStartSettings& s,
                  const DiscreteStart& d,
                  const Eigen::Ref<const Path>& incumbent, double energy);

}  // namespace bladepath
