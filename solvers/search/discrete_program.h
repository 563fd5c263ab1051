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

namespace bladepath::search {

// A challenger re-solved from the program's path is searched further (the
// cut search) only if it is within this of the incumbent, relative: the
// cut search's moves have gained a few percent at most on the test parts.
inline constexpr double kChallengerSearchMargin = 0.03;

// Two paths lie in different basins if some waypoint of one is further than
// this x the part's size from its counterpart (IsChallenger; the backends'
// own same-basin tests use it too).
inline constexpr double kAnotherBasinDistance = 0.05;
// A run within this x size of a settled result's path, on that result's face
// assignment, is converging to that result (both backends' settled reuse).
inline constexpr double kSameStateDistance = 1e-3;

struct DiscreteStartSettings {
  // The program runs at this many waypoints (or N if fewer), where a sample
  // of a few thousand points is fine against the segment length; its path
  // is then resampled to N. The basin, not the last digit, is what it finds.
  int coarse_waypoints = 13;
  int lines_per_segment = 3;  // sampling planes along the chord, per segment
  int directions = 24;        // lines per plane (two boundary points each)
  int max_waypoints = 200;    // above this the search is not run
  int max_candidates = 600;   // per waypoint, thinned evenly beyond this
  // Candidates for waypoint i must allow a path with energy up to
  // bound x (1 + margin); see DiscretePath.
  double margin = 0.02;
};

struct DiscreteStart {
  bool run = false;     // false: not run, or nothing within the bound
  int waypoints = 0;    // of the program
  int samples = 0;      // boundary points sampled
  int candidates = 0;   // candidate points kept over all waypoints
  double energy = 0.0;  // of `coarse` (the sample path itself)
  Path coarse;          // the program's path (every point a candidate)
  Path path;            // resampled to N, inside points onto the boundary
};

// Boundary points of the solid where lines in planes across the chord enter
// and leave it, for a path of `num_waypoints`. Quadric faces only (an empty
// sample otherwise).
std::vector<Vec3> SampleBoundary(const Problem& problem, int num_waypoints,
                                 const DiscreteStartSettings& s);

// The minimum-energy path over candidates, at the coarse count n_c. Waypoint
// i of a path with energy <= E lies within the ball about the straight
// line's point c_i of radius^2 (E - |G - S|^2 / n) i (n - i) / n (n = n_c - 1
// segments), so only those candidates are kept, with E = bound x (1 +
// margin) x (N - 1) / n: the coarse energy of a path of `bound` at N with
// equal segments.
DiscreteStart DiscretePath(const Problem& problem,
                           const DiscreteStartSettings& s, double bound);

// That path first, then (if one is within the bound) the best path "the
// other way round": whose middle waypoint lies on the other side of the
// chord from the first one's. Two basins that differ by which side of the
// part the path passes are thus both offered, however close their energies.
std::vector<DiscreteStart> DiscretePaths(const Problem& problem,
                                         const DiscreteStartSettings& s,
                                         double bound);

// Worth a re-solve: the program found a path within its bound, and it lies
// in another basin than the incumbent (a waypoint of the resampled path
// more than 5 % of the part's size away).
bool IsChallenger(const Problem& problem, const DiscreteStart& d,
                  const Eigen::Ref<const Path>& incumbent);
// The same, and apart from every path a re-solve has already reached
// (`solved`, e.g. the cut search's trial optima): a re-solve from a basin
// that was already solved to its optimum would only find that optimum again.
bool IsChallenger(const Problem& problem, const DiscreteStart& d,
                  const Eigen::Ref<const Path>& incumbent,
                  const std::vector<Path>& solved);

namespace internal {
// min_a offset_a + x_a q_x + y_a q_y + z_a q_z over `count` >= 1 scores,
// and the first a that attains it: the discrete program's inner loop. With
// AVX2 (checked at run time) it takes four lanes at a time and returns the
// same value and index to the bit as the plain loop, which `portable`
// forces.
int LeastScore(const double* offset, const double* x, const double* y,
               const double* z, int count, const Vec3& q, double* least,
               bool portable = false);
// Whether LeastScore's AVX2 path runs on this CPU.
bool VectorisedLeastScore();
}  // namespace internal

}  // namespace bladepath::search
