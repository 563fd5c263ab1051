#include "problems/certify/chain.h"

#include "problems/certify/ball.h"

namespace bladepath::certify {

int AppendChain(const QuadricPath& qp, const std::vector<int>& candidates,
                double energy, int node, Assignment* sigma,
                std::vector<int>* fixed, std::vector<TreeNode>* tree,
                std::vector<Leaf>* leaves) {
  const int faces = static_cast<int>(qp.faces.size());
  std::vector<bool> open(faces);
  for (const int w : candidates) {
    if ((*sigma)[w] >= 0) continue;
    int open_count = 0;
    for (int f = 0; f < faces; ++f) {
      open[f] = !BallExcludes(qp, w, f, energy);
      open_count += open[f];
      if (open_count > 1) break;
    }
    if (open_count > 1) continue;
    (*tree)[node].branch = w;
    int next = -1;
    for (int f = 0; f < faces; ++f) {
      const int id = static_cast<int>(tree->size());
      tree->push_back(TreeNode{node, w, f, -1, {}, false, {}});
      (*tree)[node].children.push_back(id);
      if (open[f]) {
        next = id;
        continue;
      }
      leaves->push_back(Leaf{id, {}, {}, Eigen::VectorXd(), 0.0, energy, w});
    }
    if (next < 0) return -1;
    (*sigma)[w] = (*tree)[next].face;
    fixed->push_back(w);
    node = next;
  }
  return node;
}

}  // namespace bladepath::certify
