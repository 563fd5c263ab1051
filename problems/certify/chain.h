#pragma once

#include <vector>

#include "problems/certify/branch_bound.h"
#include "problems/certify/dual_bound.h"

namespace bladepath::certify {

// A chain of face branches with no dual solve in between. For each
// waypoint of `candidates` in order, the faces its Cauchy-Schwarz ball does
// not miss at `energy` (ball.h) are counted; a waypoint with at most one is
// branched at the chain's present end: every child whose face the ball
// misses becomes a ball leaf, and the one child left (if any) is the
// chain's new end, so the internal nodes need no proof of their own. A
// waypoint with two or more such faces, or one already fixed, is skipped.
// `sigma` gets the faces fixed and `fixed` their waypoints. Returns the
// chain's end (`node` where nothing was fixed), or -1 where some waypoint's
// children all closed.
int AppendChain(const QuadricPath& qp, const std::vector<int>& candidates,
                double energy, int node, Assignment* sigma,
                std::vector<int>* fixed, std::vector<TreeNode>* tree,
                std::vector<Leaf>* leaves);

}  // namespace bladepath::certify
