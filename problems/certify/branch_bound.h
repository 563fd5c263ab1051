#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "problems/certify/dual_bound.h"
#include "problems/certify/search_status.h"
#include "problems/certify/spatial.h"
#include "problems/problem.h"

namespace bladepath::certify {

struct BranchBoundOptions {
  double tol = 1e-6;  // relative gap (upper - lower) / upper
  double max_time_s = 30.0;
  long max_nodes = 200000;
  // The dual ascents' Newton steps summed over all nodes: a limit on the
  // work that, unlike time, does not depend on the machine.
  long max_newton_steps = std::numeric_limits<long>::max();
  // Stop early (SearchStop::kStalled) once some rule's share of max_time_s
  // has passed with the gap (upper - best open bound) / upper still above
  // its gap: a search whose gap barely moves hands its time to another
  // method (Certify's inscribed solids). None by default.
  struct StallRule {
    double share;
    double gap;
  };
  std::vector<StallRule> stall;
  // A path (N x 3) whose energy, if feasible, is the first upper bound.
  std::optional<Path> incumbent;
  // Polish incumbents on their faces (polish.h). Off where the caller
  // polishes the proof's path with its own local solver (the search layer's
  // global strategy and proof search, the per-result bound).
  bool polish = true;
  // Range splits from a node's own Lagrangian (range.h) before each
  // spatial split.
  bool ranges = true;
  // Fix every violating waypoint whose children all close by their balls
  // but one before the next dual solve (chain.h), not one per node.
  bool batch = true;
  // Try the incumbent's KKT multipliers for a node's assignment (one
  // verification) before its dual ascent.
  bool incumbent_proof = true;
  // Close a node with a duality gap on a circular cylinder by the polar
  // bound (polar.h) instead of splitting it spatially.
  bool polar = true;
};

// One node of the proof tree. The root constrains no waypoint; every other
// node fixes `face` at `waypoint` on top of its parent's assignment, or
// (face -1, a child of a spatial split) adds the cut its parent's split
// gives it. A branched node's children fix `branch` to every face, once
// each; a spatially split node (`spatial`) has two children, the first
// confining `branch` to a.p in [split.lo, split.at], the second to
// [split.at, split.hi]. A range split (`range`, range.h) has three: the
// half-space a.p <= split.lo, the slab [split.lo, split.hi] and the
// half-space a.p >= split.hi.
struct TreeNode {
  int parent = -1;
  int waypoint = -1;
  int face = -1;
  int branch = -1;  // -1: a leaf
  std::vector<int> children;
  bool spatial = false;
  SpatialSplit split;
  bool range = false;
};

// A leaf's proof: the dual bound of its assignment at these multipliers,
// verified with this shift (VerifyBound); or, with ball_waypoint >= 0, the
// Cauchy-Schwarz ball of that waypoint at energy `bound` missing its face
// (BallExcludes); a ball leaf's assignment is its node's in the tree, and
// its sigma and cuts are left empty (a chain of N waypoints has 2N); or,
// with polar_face >= 0, the polar bound by cases on that circular cylinder
// (polar_cases.h): PolarCases::Bound of the node's assignment at energy
// `bound` is at least `bound`.
struct Leaf {
  int node = 0;
  Assignment sigma;
  std::vector<Cut> cuts;   // the node's cuts, in the order of its ancestors
  Eigen::VectorXd lambda;  // per free waypoint, then per cut
  double shift = 0.0;
  double bound = 0.0;
  int ball_waypoint = -1;
  int polar_face = -1;
};

struct BranchBoundResult {
  CertifyStatus status = CertifyStatus::kNotCertifiable;
  std::string reason;  // why not certified, if not
  SearchStop stop = SearchStop::kNone;
  double lower_bound = -std::numeric_limits<double>::infinity();
  double upper_bound = std::numeric_limits<double>::infinity();
  long spatial_splits = 0;  // nodes split spatially
  long range_splits = 0;    // range splits (range.h)
  long polar_leaves = 0;    // nodes closed by the polar bound (polar.h)
  Path best_path;           // the upper bound's path (empty if none found)
  long nodes = 0;           // dual bounds computed
  long newton_steps = 0;    // over all nodes
  std::vector<TreeNode> tree;
  std::vector<Leaf> leaves;
  double wall_time_ms = 0.0;
  double cpu_time_ms = 0.0;  // this process's CPU time over the same span
};

// Branch and bound over which face holds each free waypoint (outside: some
// F_m(p_i) <= 0; on_surface: some F_m(p_i) = 0), and spatially (a slab of
// one waypoint, spatial.h) where a node's relaxed minimiser is feasible
// but its bound is not tight. lower_bound is the minimum of the leaves'
// verified bounds and of the energies of the balls spatial splits start
// from, a rigorous bound on the optimum.
BranchBoundResult BranchAndBound(const Problem& problem,
                                 const BranchBoundOptions& options = {});

// The end of a search: lower_bound is the least leaf bound and ball-split
// energy; status certified where the gap is within tol, else
// not_certifiable for `stuck` (with its reason) or time_limit, each with a
// reason where none was set.
void ConcludeSearch(double tol, bool stuck, const std::string& stuck_reason,
                    BranchBoundResult* res);

// The path with its free waypoints moved onto the solid (outside: inside
// points to just outside; on_surface: onto the boundary); true with its
// energy if it is then feasible to 1e-9 m (the project's tolerance).
bool MakeFeasible(const Problem& problem, const Path& path, Path* feasible,
                  double* energy);

}  // namespace bladepath::certify
