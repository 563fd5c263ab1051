#include "problems/certify/chain.h"

#include "problems/certify/ball.h"

namespace bladepath::certify {

std::vector<ChainLink> PlanChain(const QuadricPath& qp,
                                 const std::vector<int>& candidates,
                                 double energy, const Assignment& sigma) {
  const int faces = static_cast<int>(qp.faces.size());
  std::vector<ChainLink> links;
  for (const int w : candidates) {
    if (sigma[w] >= 0) continue;
    int open = -1;
    int open_count = 0;
    for (int f = 0; f < faces && open_count < 2; ++f) {
      if (!BallExcludes(qp, w, f, energy)) {
        open = f;
        ++open_count;
      }
    }
    if (open_count > 1) continue;
    links.push_back(ChainLink{w, open});
    if (open < 0) break;
  }
  return links;
}

int AppendChain(const QuadricPath& qp, const std::vector<ChainLink>& links,
                double energy, int node, Assignment* sigma,
                std::vector<TreeNode>* tree, std::vector<Leaf>* leaves) {
  const int faces = static_cast<int>(qp.faces.size());
  for (const ChainLink& link : links) {
    (*tree)[node].branch = link.waypoint;
    int next = -1;
    for (int f = 0; f < faces; ++f) {
      const int id = static_cast<int>(tree->size());
      tree->push_back(TreeNode{node, link.waypoint, f, -1, {}, false, {}});
      (*tree)[node].children.push_back(id);
      if (f == link.face) {
        next = id;
        continue;
      }
      leaves->push_back(
          Leaf{id, {}, {}, Eigen::VectorXd(), 0.0, energy, link.waypoint});
    }
    if (next < 0) return -1;
    (*sigma)[link.waypoint] = link.face;
    node = next;
  }
  return node;
}

bool IncumbentProof(const QuadricPath& qp, const Assignment& sigma,
                    const Path& incumbent, Leaf* leaf) {
  if (incumbent.rows() != qp.num_free + 2) return false;
  Eigen::VectorXd lambda;
  const SoundBound s = PathKktProof(qp, sigma, incumbent, &lambda);
  if (!s.valid) return false;
  *leaf = Leaf{0, sigma, {}, lambda, s.shift, s.bound};
  return true;
}

}  // namespace bladepath::certify
