#include "problems/certify/range.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "problems/certify/block_tridiag.h"
#include "problems/certify/branch_bound.h"
#include "problems/certify/dual_terms.h"

namespace bladepath::certify {
namespace {

// The verified bound of the half-space `side` of `slab` over the node's
// `cuts` (the slab's chain included): lambda, zeros for the chain's slabs,
// then nu on the half-space.
bool ProveHalfSpace(const QuadricPath& qp, const Assignment& sigma,
                    const std::vector<Cut>& cuts, const Eigen::VectorXd& lambda,
                    const Cut& slab, int side, double nu, double shift,
                    Eigen::VectorXd* out_lambda, double* out_shift,
                    double* out_bound) {
  std::vector<Cut> with = cuts;
  with.push_back(RangeHalfSpace(slab, side));
  Eigen::VectorXd l = Eigen::VectorXd::Zero(qp.num_free + with.size());
  l.head(lambda.size()) = lambda;
  l[l.size() - 1] = nu;
  SoundBound s = VerifyBound(qp, sigma, with, l, shift);
  if (!s.valid && shift > 0.0) s = VerifyBound(qp, sigma, with, l, 0.0);
  if (!s.valid) return false;
  *out_lambda = l;
  *out_shift = s.shift;
  *out_bound = s.bound;
  return true;
}

// What the ranges of one node share: H's factor, x*, L* and the spread.
struct NodeLagrangian {
  internal::Terms terms;
  std::vector<Mat3> diag, spread;
  BlockVector x;
  double slack = 0.0;
};

bool MakeNodeLagrangian(const QuadricPath& qp, const Assignment& sigma,
                        const std::vector<Cut>& cuts,
                        const Eigen::VectorXd& lambda, double target,
                        NodeLagrangian* n) {
  std::string why;
  if (lambda.size() != qp.num_free + static_cast<int>(cuts.size()) ||
      !internal::MakeTerms(qp, sigma, cuts, &n->terms, &why)) {
    return false;
  }
  internal::BuildDiag(qp, n->terms, lambda, &n->diag, nullptr);
  BlockTridiagCholesky chol;
  if (!chol.Factor(n->diag, internal::kOff)) return false;
  n->x = internal::Rhs(qp, n->terms, lambda);
  chol.Solve(&n->x);
  const Path p = internal::FullPath(qp, n->x);
  double l_star, err;
  internal::SoundLagrangian(qp, n->terms, lambda, p, &l_star, &err);
  n->slack = target - l_star;
  if (!(n->slack > 0.0) || !std::isfinite(n->slack)) return false;
  n->spread = InverseDiagonalBlocks(n->diag, internal::kOff);
  return true;
}

// The range of a.p_w (a exact) over `chain` (the node's cuts and the
// slabs before it); false unless both half-spaces verify to target.
bool ProveRange(const QuadricPath& qp, const Assignment& sigma,
                const std::vector<Cut>& chain, const Eigen::VectorXd& lambda,
                double shift, double target, const NodeLagrangian& n, int w,
                const Vec3& a, RangeSplit* split) {
  const double sigma2 = a.dot(n.spread[w] * a);
  if (!(sigma2 > 0.0) || !std::isfinite(sigma2)) return false;
  const double centre = a.dot(n.x.row(w).transpose());
  // 1 % wider than the computed ellipsoid's range: the half-spaces'
  // verified bounds then clear the target by about 2 % of the slack.
  const double r = 1.01 * std::sqrt(2.0 * n.slack * sigma2);
  double lo = centre - r, hi = centre + r, at = centre;
  if (!GridInterval(&lo, &hi, &at)) return false;
  const Cut slab{w, a, lo, hi, 0};
  QuadricCoefficients q;
  if (!CutQuadric(slab, &q)) return false;
  split->cut = slab;
  for (int k = 0; k < 2; ++k) {
    const int side = k == 0 ? -1 : 1;
    // The multiplier that maximises L* + nu (hi - a.x*) - nu^2 sigma2 / 2.
    const double nu = (side < 0 ? centre - lo : hi - centre) / sigma2;
    if (!(nu >= 0.0) ||
        !ProveHalfSpace(qp, sigma, chain, lambda, slab, side, nu, shift,
                        &split->lambda[k], &split->shift[k],
                        &split->bound[k]) ||
        !(split->bound[k] >= target)) {
      return false;
    }
  }
  return true;
}

}  // namespace

bool LagrangianRange(const QuadricPath& qp, const Assignment& sigma,
                     const std::vector<Cut>& cuts,
                     const Eigen::VectorXd& lambda, double shift, double target,
                     int waypoint, const Vec3& a, RangeSplit* split) {
  if (waypoint < 0 || waypoint >= qp.num_free) return false;
  // Scaled multipliers trade L* for a better-conditioned H (H(theta
  // lambda) = theta H(lambda) + (1 - theta) 2 (L_path x I)): at the dual
  // optimum H is nearly singular along the direction where the gap lives,
  // and the range there is far wider than the part.
  constexpr double kThetas[] = {1.0, 0.99, 0.9, 0.7, 0.5, 0.3};
  double best_width = std::numeric_limits<double>::infinity();
  double best_theta = -1.0;
  NodeLagrangian best;
  for (const double theta : kThetas) {
    NodeLagrangian n;
    const Eigen::VectorXd l = theta * lambda;
    if (!MakeNodeLagrangian(qp, sigma, cuts, l, target, &n)) continue;
    const double width = n.slack * a.dot(n.spread[waypoint] * a);
    if (width < best_width) {
      best_width = width;
      best_theta = theta;
      best = std::move(n);
    }
  }
  if (best_theta < 0.0) return false;
  return ProveRange(qp, sigma, cuts, best_theta * lambda,
                    best_theta == 1.0 ? shift : 0.0, target, best, waypoint, a,
                    split);
}

int AppendRangeSplit(const RangeSplit& rs, int node, const Assignment& sigma,
                     std::vector<Cut>* cuts, std::vector<TreeNode>* tree,
                     std::vector<Leaf>* leaves) {
  const int w = rs.cut.waypoint;
  TreeNode& n = (*tree)[node];
  n.branch = w;
  n.range = true;
  n.split.waypoint = w;
  n.split.a = rs.cut.a;
  n.split.lo = rs.cut.lo;
  n.split.hi = rs.cut.hi;
  n.split.from_ball = false;
  int slab = -1;
  for (int side = -1; side <= 1; ++side) {
    const int id = static_cast<int>(tree->size());
    tree->push_back(TreeNode{node, w, -1, -1, {}, false, {}});
    (*tree)[node].children.push_back(id);
    if (side == 0) {
      slab = id;
      continue;
    }
    const int k = side < 0 ? 0 : 1;
    std::vector<Cut> leaf_cuts = *cuts;
    leaf_cuts.push_back(RangeHalfSpace(rs.cut, side));
    leaves->push_back(
        Leaf{id, sigma, leaf_cuts, rs.lambda[k], rs.shift[k], rs.bound[k]});
  }
  cuts->push_back(rs.cut);
  return slab;
}

}  // namespace bladepath::certify
