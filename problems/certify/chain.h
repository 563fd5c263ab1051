#pragma once

#include <vector>

#include "problems/certify/branch_bound.h"
#include "problems/certify/dual_bound.h"

namespace bladepath::certify {

// One face branch of a chain: `waypoint` fixed to `face`, the one face its
// Cauchy-Schwarz ball (ball.h) does not miss; face -1 where the ball
// misses every face (the chain's node then closes).
struct ChainLink {
  int waypoint;
  int face;
};

// The links of a chain below a node of assignment `sigma`: each waypoint
// of `candidates`, in order, that is unassigned and whose ball at `energy`
// misses all faces but at most one; it ends after the first that misses
// them all.
std::vector<ChainLink> PlanChain(const QuadricPath& qp,
                                 const std::vector<int>& candidates,
                                 double energy, const Assignment& sigma);

// Appends the chain below `node`: each link's node branches on its
// waypoint, every child but the link's face becomes a ball leaf at
// `energy`, and the link's child is the next link's node. Internal nodes
// need no proof of their own. `sigma` gets the faces fixed. Returns the
// chain's end (`node` for no links), or -1 where the last link closes.
int AppendChain(const QuadricPath& qp, const std::vector<ChainLink>& links,
                double energy, int node, Assignment* sigma,
                std::vector<TreeNode>* tree, std::vector<Leaf>* leaves);

// The proof of an assignment at the incumbent's own multipliers
// (PathKktProof). False if the incumbent has the wrong shape or the proof
// does not verify; `leaf` gets the proof (node 0, no cuts).
bool IncumbentProof(const QuadricPath& qp, const Assignment& sigma,
                    const Path& incumbent, Leaf* leaf);

}  // namespace bladepath::certify
