#pragma once

// Ranges from a node's own Lagrangian (docs/certify.md, "Range splits"). At
// multipliers lambda with H(lambda) positive definite, L(x) = L* + 1/2
// (x - x*)^T H (x - x*) <= E(x) on the node's paths, so a path with E <
// target has a.p_w within sqrt(2 (target - L*) a^T [H^-1]_ww a) of a.x*_w,
// at every waypoint w at once. A range split records one such range as
// three children: the half-spaces a.p_w <= lo and a.p_w >= hi, leaves whose
// dual bounds (lambda plus a multiplier on the half-space; H unchanged) are
// verified like any leaf, and the slab lo <= a.p_w <= hi, where the search
// goes on with the product cut (a.p_w - lo)(a.p_w - hi) <= 0. The three
// cover every path, so no proof rests on the computed x* or [H^-1]_ww.
#include <Eigen/Core>
#include <vector>

#include "problems/certify/dual_bound.h"
#include "problems/certify/spatial.h"

namespace bladepath::certify {

// One range split: the slab `cut` (side 0) and the verified proofs of its
// two half-spaces (index 0: a.p <= lo, 1: a.p >= hi), each over the node's
// cuts and then the half-space (multipliers likewise).
struct RangeSplit {
  Cut cut;
  Eigen::VectorXd lambda[2];
  double shift[2] = {0.0, 0.0};
  double bound[2] = {0.0, 0.0};
};

// The half-space of a range split's outer child: side -1 or +1.
inline Cut RangeHalfSpace(const Cut& slab, int side) {
  Cut c = slab;
  c.side = side;
  return c;
}

// The range of a.p_w (w = waypoint, a as given, exact) that the node
// (sigma, cuts) proves at multipliers theta lambda (one per free waypoint,
// then per cut; theta in (0, 1] the one of a few that gives the narrowest
// computed range) for the paths with E < target: false unless both
// half-spaces verify to at least target. `shift` is tried first where
// theta = 1 (the node's proof's shift).
bool LagrangianRange(const QuadricPath& qp, const Assignment& sigma,
                     const std::vector<Cut>& cuts,
                     const Eigen::VectorXd& lambda, double shift, double target,
                     int waypoint, const Vec3& a, RangeSplit* split);

struct TreeNode;
struct Leaf;

// Appends range split rs under tree node `node` (assignment sigma, cuts
// *cuts): its half-spaces as leaves with their proofs, and the slab child,
// whose id is returned; *cuts gains the slab.
int AppendRangeSplit(const RangeSplit& rs, int node, const Assignment& sigma,
                     std::vector<Cut>* cuts, std::vector<TreeNode>* tree,
                     std::vector<Leaf>* leaves);

}  // namespace bladepath::certify
