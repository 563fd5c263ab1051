#include "problems/certify/branch_bound.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <optional>
#include <queue>
#include <utility>

#include "problems/certify/ball.h"
#include "problems/certify/chain.h"
#include "problems/certify/feasible.h"
#include "problems/certify/polar.h"
#include "problems/certify/polar_cases.h"
#include "problems/certify/polish.h"
#include "problems/certify/range.h"
#include "problems/metrics.h"

namespace bladepath::certify {
namespace {

// The full ascent of a node that is then split spatially only picks the
// split and proves a bound its children inherit; past a few dozen Newton
// steps it gains digits that do not matter (on the cross-check's thin
// cones it often ran to its 400-step limit for a gain of 1e-9 relative),
// and a node's cost is its steps.
constexpr int kFullAscentSteps = 25;

// The longest chain (chain.h) whose end the incumbent does not close.
constexpr int kChainLimit = 1;

// The shortest chain whose end, where the incumbent does not close it, one
// dual ascent tries to close: it costs about a node, and closes long chains
// (extra/tip-N10000's first, 9998 links) but not short ones (2-13 links).
constexpr size_t kAscentChainLinks = 32;

struct Pending {
  int node;
  Assignment sigma;
  std::vector<Cut> cuts;
  // The parent's proof, valid for this node too (a subset of its paths):
  // its multipliers with 0 at the newly fixed waypoint.
  Eigen::VectorXd lambda;
  double shift;
  double bound;
  // Warm starts for the newly fixed waypoints' multipliers (the proof
  // above keeps 0 there): the KKT estimate where the incumbent lies on the
  // face.
  std::vector<std::pair<int, double>> warm_new;
  bool operator<(const Pending& o) const { return bound > o.bound; }
};

}  // namespace

BranchBoundResult BranchAndBound(const Problem& problem,
                                 const BranchBoundOptions& options) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  const std::clock_t cpu0 = std::clock();
  auto elapsed_s = [&] {
    return std::chrono::duration<double>(Clock::now() - t0).count();
  };
  BranchBoundResult res;
  QuadricPath qp;
  if (!ToQuadricPath(problem, &qp, &res.reason)) {
    res.status = CertifyStatus::kNotCertifiable;
    return res;
  }
  const int m = qp.num_free;
  const int faces = static_cast<int>(qp.faces.size());
  if (options.incumbent) {
    if (IsFeasible(problem, *options.incumbent) &&
        options.incumbent->rows() == problem.num_waypoints) {
      res.best_path = *options.incumbent;
      res.upper_bound = PathEnergy(res.best_path);
    }
  }
  // A path moved onto the solid and polished (polish.h) where the gap may
  // be the incumbent's: the given incumbent, nodes about to be split
  // spatially (`polish`), and the first kEarlyPolishes improvements, whose
  // early upper bound steers the search; a polish costs several nodes'
  // dual ascents, so not every improvement gets one.
  constexpr int kEarlyPolishes = 6;
  int early_polishes = 0;
  auto offer = [&](const Path& path, bool polish) {
    Path feasible;
    double e;
    if (!MakeFeasible(problem, path, &feasible, &e)) return;
    if (!options.polish) polish = false;
    if (options.polish && !polish && e < res.upper_bound &&
        early_polishes < kEarlyPolishes) {
      ++early_polishes;
      polish = true;
    }
    Path polished;
    double pe;
    if (polish && PolishPath(problem, feasible, e, &polished, &pe)) {
      feasible = polished;
      e = pe;
    }
    if (e < res.upper_bound) {
      res.upper_bound = e;
      res.best_path = feasible;
    }
  };
  if (options.incumbent) offer(*options.incumbent, true);
  // On a circular cylinder (polar.h) the polar bound's two paths, even
  // angles either way round: one of them is the optimum. (Callers that
  // polish with their own solver keep their incumbent.)
  const int polar_face = options.polar ? CircularCylinderFace(qp) : -1;
  std::optional<PolarCases> cases;
  double polar_bound = -std::numeric_limits<double>::infinity();
  if (polar_face >= 0) polar_bound = cases.emplace(qp, polar_face).polar();
  if (polar_face >= 0 && options.polish) {
    for (const bool way : {true, false}) {
      offer(PolarPath(qp, polar_face, way), false);
    }
  }
  // Nodes whose bound reaches this are closed (0.999: closing exactly at
  // the tolerance would leave the gap a rounding above it).
  auto threshold = [&] {
    return res.upper_bound * (1.0 - 0.999 * options.tol);
  };
  const double size = problem.Size();
  // Closes a node as a polar leaf (polar_cases.h) at the polar bound, else
  // at the threshold, where its cases reach that energy; a node's failed
  // test is not repeated at the same threshold.
  std::pair<int, double> failed{-1, 0.0};
  auto polar_closes = [&](int node, const Assignment& sigma) {
    if (failed == std::pair<int, double>{node, threshold()}) return false;
    double energy = polar_bound;
    bool closes = cases->Bound(sigma, energy, energy) >= energy;
    if (!closes && threshold() < polar_bound) {
      energy = threshold();
      closes = cases->Bound(sigma, energy, energy) >= energy;
    }
    if (closes) {
      res.leaves.push_back(
          Leaf{node, {}, {}, Eigen::VectorXd(), 0.0, energy, -1, polar_face});
      ++res.polar_leaves;
    }
    if (!closes) failed = {node, threshold()};
    return closes;
  };

  auto IncumbentCloses = [&](const Assignment& sigma,
                             const std::vector<Cut>& cuts,
                             Leaf* leaf = nullptr) {
    Leaf l;
    if (!options.incumbent_proof || !cuts.empty() ||
        !IncumbentProof(qp, sigma, res.best_path, &l) ||
        !(l.bound >= threshold())) {
      return false;
    }
    if (leaf) *leaf = l;
    return true;
  };
  // The incumbent's energy when its multipliers last failed a long chain.
  double chain_failed_at = std::numeric_limits<double>::quiet_NaN();
  std::priority_queue<Pending> queue;
  res.tree.push_back(TreeNode{});
  queue.push(Pending{0,
                     Assignment(m, -1),
                     {},
                     Eigen::VectorXd::Zero(m),
                     0.0,
                     -std::numeric_limits<double>::infinity(),
                     {}});
  bool stuck = false;
  std::string stuck_reason;
  auto close_as_parent = [&](const Pending& p) {
    res.leaves.push_back(
        Leaf{p.node, p.sigma, p.cuts, p.lambda, p.shift, p.bound});
  };
  while (!queue.empty()) {
    if (queue.top().bound >= threshold()) break;  // every rest is closed
    if (res.newton_steps >= options.max_newton_steps) {
      res.stop = SearchStop::kNewtonStepLimit;
    } else if (res.nodes >= options.max_nodes) {
      res.stop = SearchStop::kNodeLimit;
    } else if (elapsed_s() > options.max_time_s) {
      res.stop = SearchStop::kTimeLimit;
    } else if (res.nodes > 0) {
      const double gap =
          (res.upper_bound - queue.top().bound) / res.upper_bound;
      for (const BranchBoundOptions::StallRule& rule : options.stall) {
        if (elapsed_s() > rule.share * options.max_time_s &&
            !(gap <= rule.gap)) {
          res.stop = SearchStop::kStalled;
        }
      }
    }
    if (res.stop != SearchStop::kNone) {
      res.reason = SearchStopName(res.stop);
      break;
    }
    const Pending cur = queue.top();
    queue.pop();
    ++res.nodes;
    // The polar bound first where it closes the node: no dual solve. (Below
    // the threshold it can be loose; the node's dual comes first there.)
    if (polar_bound >= threshold() && polar_closes(cur.node, cur.sigma)) {
      continue;
    }
    // At a chain's end (two or more waypoints newly fixed) the incumbent's
    // multipliers (chain.h) come first; elsewhere they rarely close a node,
    // and a verification costs about a Newton step.
    Leaf by_incumbent;
    if (cur.warm_new.size() > 1 &&
        IncumbentCloses(cur.sigma, cur.cuts, &by_incumbent)) {
      by_incumbent.node = cur.node;
      res.leaves.push_back(by_incumbent);
      continue;
    }
    // First a dual solve that may stop once pruning is out of reach; where
    // that leaves nothing to branch on, a full one.
    Leaf proof;
    int branch = -1;
    bool closed = false;
    // Warm starts from a parent's multipliers, on the boundary of positive
    // definiteness, leave a new cut's multiplier no room to grow: nodes
    // with cuts start cold.
    Eigen::VectorXd warm;
    if (cur.cuts.empty()) {
      warm = cur.lambda;
      for (const auto& [w, l] : cur.warm_new) warm[w] = l;
    }
    Eigen::VectorXd last_lambda;
    Path last_minimiser;
    std::vector<std::pair<double, int>> violators;  // depth, waypoint
    for (const bool early : {true, false}) {
      DualOptions dopt;
      dopt.stop_above = threshold();
      dopt.stop_if_unreachable = early && std::isfinite(dopt.stop_above);
      if (!early) dopt.max_newton = kFullAscentSteps;
      DualResult r = MaximiseDual(qp, cur.sigma, cur.cuts, warm, dopt);
      res.newton_steps += r.newton_steps;
      // A warm start can stall the ascent at the parent's bound where a
      // cold start proves far more (cross-check seed 10, middle9 on_surface:
      // 0.126 against 0.635, optimum 0.129): retry cold, keep the higher.
      if (early && warm.size() > 0 &&
          !(r.sound.valid && r.sound.bound > cur.bound)) {
        DualResult cold =
            MaximiseDual(qp, cur.sigma, cur.cuts, Eigen::VectorXd(), dopt);
        res.newton_steps += cold.newton_steps;
        if (cold.sound.valid &&
            (!r.sound.valid || cold.sound.bound > r.sound.bound)) {
          r = std::move(cold);
        }
      }
      // The reverse for a node with cuts: a cold ascent can stall below
      // the parent's bound (its multipliers prove the parent's bound here
      // too), so retry from them, moved off the boundary of positive
      // definiteness, and keep the higher verified bound.
      if (early && !cur.cuts.empty() && std::isfinite(cur.bound) &&
          !(r.sound.valid && r.sound.bound > cur.bound)) {
        Eigen::VectorXd from_parent = 0.999 * cur.lambda;
        DualResult again =
            MaximiseDual(qp, cur.sigma, cur.cuts, from_parent, dopt);
        res.newton_steps += again.newton_steps;
        if (again.sound.valid &&
            (!r.sound.valid || again.sound.bound > r.sound.bound)) {
          r = std::move(again);
        }
      }
      warm = r.lambda;
      last_lambda = r.lambda;
      last_minimiser = r.minimiser;
      proof = Leaf{cur.node, cur.sigma,     cur.cuts,
                   r.lambda, r.sound.shift, r.sound.bound};
      if (!r.sound.valid || !(r.sound.bound >= cur.bound)) {
        proof = Leaf{cur.node,   cur.sigma, cur.cuts,
                     cur.lambda, cur.shift, cur.bound};
      }
      // Only a node to branch offers its minimiser (onto the solid): a
      // closing node's never lowered the incumbent on the middle part, the
      // bench or seed 1, and its projection cost 15 % of certify's time.
      const bool closes = proof.bound >= threshold() || !r.sound.valid;
      if (!closes && r.minimiser.rows() == problem.num_waypoints) {
        offer(r.minimiser, false);
      }
      if (closes) {
        if (!r.sound.valid && proof.bound < threshold()) {
          stuck = true;
          stuck_reason = "a node's dual bound could not be verified (" +
                         r.sound.reason + ")";
        }
        closed = true;
        break;
      }
      // Branch on the free unassigned waypoint deepest in violation.
      const double least = 1e-12 * size;
      double worst = least;
      violators.clear();
      for (int i = 0; i < m; ++i) {
        if (cur.sigma[i] >= 0) continue;
        const double v = Violation(problem, r.minimiser.row(i + 1).transpose());
        if (v > least) violators.emplace_back(v, i);
        if (v > worst) {
          worst = v;
          branch = i;
        }
      }
      if (branch >= 0) break;
    }
    if (closed) {
      res.leaves.push_back(proof);
      continue;
    }
    if (branch < 0) {
      // The relaxed minimiser satisfies every constraint: part of the gap
      // may be the incumbent's, which a polish of that path closes. (Without
      // the polish it was offered above as it is: nothing to redo.)
      if (options.polish) {
        offer(last_minimiser, true);
        if (proof.bound >= threshold()) {
          res.leaves.push_back(proof);
          continue;
        }
      }
      // The polar bound has no such gap: it closes the node where it beats
      // the dual, else a waypoint whose ball reaches another face branches.
      if (polar_bound > proof.bound) {
        if (polar_closes(cur.node, cur.sigma)) continue;
        branch = UncoveredWaypoint(qp, cur.sigma, polar_face,
                                   std::min(polar_bound, threshold()));
        if (branch >= 0) violators.emplace_back(0.0, branch);
      }
    }
    if (branch < 0) {
      // Every constraint left out holds at the relaxed minimiser: the
      // gap is a duality gap of this assignment (e.g. a wrap about pi or
      // more round a convex face), which face branching cannot close.
      // Split the waypoint where it lives: two slabs, each child's with
      // its own multiplier. Where this node's own proof gives a narrower
      // range at that waypoint and direction (range.h), a range split comes
      // first: its two half-spaces are closed by their own proofs and the
      // spatial split divides its slab, which joins with multiplier 0 (the
      // node's proof holds there).
      Pending at = cur;
      SpatialSplit split;
      bool chosen = ChooseSplit(qp, at.sigma, at.cuts, last_lambda,
                                last_minimiser, threshold(), &split);
      RangeSplit rs;
      if (chosen && options.ranges &&
          LagrangianRange(qp, at.sigma, at.cuts, proof.lambda, proof.shift,
                          threshold(), split.waypoint, split.a, &rs) &&
          rs.cut.hi - rs.cut.lo < 0.9 * (split.hi - split.lo)) {
        ++res.range_splits;
        at.node = AppendRangeSplit(rs, at.node, at.sigma, &at.cuts, &res.tree,
                                   &res.leaves);
        proof.lambda.conservativeResize(proof.lambda.size() + 1);
        proof.lambda[proof.lambda.size() - 1] = 0.0;
        proof.node = at.node;
        proof.cuts = at.cuts;
        chosen = NarrowSplit(at.cuts, last_minimiser, &split);
      }
      if (!chosen) {
        stuck = true;
        stuck_reason =
            "duality gap at a node whose relaxed minimiser satisfies every "
            "constraint, and no exact spatial split of it was found";
        res.leaves.push_back(proof);
        continue;
      }
      ++res.spatial_splits;
      TreeNode& node = res.tree[at.node];
      node.branch = split.waypoint;
      node.spatial = true;
      node.split = split;
      for (int side = 0; side < 2; ++side) {
        const int id = static_cast<int>(res.tree.size());
        res.tree.push_back(
            TreeNode{at.node, split.waypoint, -1, -1, {}, false, {}});
        res.tree[at.node].children.push_back(id);
        Pending child{id,          at.sigma,    at.cuts, proof.lambda,
                      proof.shift, proof.bound, {}};
        child.cuts.push_back(Cut{split.waypoint, split.a,
                                 side == 0 ? split.lo : split.at,
                                 side == 0 ? split.at : split.hi});
        child.lambda.conservativeResize(child.lambda.size() + 1);
        child.lambda[child.lambda.size() - 1] = 0.0;
        queue.push(std::move(child));
      }
      continue;
    }
    // The violating waypoints whose children all close by their balls but
    // one are fixed before the next dual solve (chain.h); their
    // multipliers in the node's proof are 0 already. A chain longer than
    // kChainLimit is kept whole only where its end closes, by the
    // incumbent's multipliers (a cylinder's wrap) or by one dual ascent
    // (a thin cone's tip at N = 10 000): elsewhere most of those waypoints
    // end off their faces, and one link per node branches on fewer.
    Assignment sigma = cur.sigma;
    std::vector<ChainLink> links;
    Leaf chain_proof;  // the ascent's proof of a long chain's end
    bool chain_closed = false;
    int at_node = cur.node;
    if (options.batch) {
      // Planned only where the deepest waypoint itself has one open face
      // (on the cambered sections testing every violating waypoint's balls
      // costs more than the few nodes a chain saves), and not again before
      // the incumbent changes once its multipliers failed a long chain.
      links = PlanChain(qp, {branch}, threshold(), sigma);
      if (!links.empty() && links.back().face >= 0 &&
          !(res.upper_bound == chain_failed_at)) {
        std::sort(
            violators.begin(), violators.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
        std::vector<int> order;
        for (const auto& v : violators) order.push_back(v.second);
        links = PlanChain(qp, order, threshold(), sigma);
        if (static_cast<int>(links.size()) > kChainLimit &&
            links.back().face >= 0) {
          Assignment end = sigma;
          for (const ChainLink& l : links) end[l.waypoint] = l.face;
          if (!IncumbentCloses(end, cur.cuts)) {
            // The ascent at a long chain's end, from the node's proof and
            // the incumbent's KKT estimates at the links (matrix-free for
            // many rows, ascent_cg.h), may close it where the incumbent's
            // own multipliers do not: the whole chain is then one node.
            DualResult r;
            if (links.size() >= kAscentChainLinks) {
              Eigen::VectorXd warm = proof.lambda;
              for (const ChainLink& l : links) {
                warm[l.waypoint] =
                    KktEstimate(qp, res.best_path, l.waypoint, l.face, size);
              }
              DualOptions dopt;
              dopt.stop_above = threshold();
              dopt.stop_if_unreachable = true;
              r = MaximiseDual(qp, end, cur.cuts, warm, dopt);
              ++res.nodes;
              res.newton_steps += r.newton_steps;
            }
            if (r.sound.valid && r.sound.bound >= threshold()) {
              chain_closed = true;
              chain_proof = Leaf{cur.node, end,           cur.cuts,
                                 r.lambda, r.sound.shift, r.sound.bound};
            } else {
              chain_failed_at = res.upper_bound;
              links.resize(kChainLimit);
            }
          }
        }
      }
      at_node = AppendChain(qp, links, threshold(), cur.node, &sigma, &res.tree,
                            &res.leaves);
      if (at_node < 0) continue;  // every path of the node is above U
      if (chain_closed) {
        chain_proof.node = at_node;
        res.leaves.push_back(chain_proof);
        continue;
      }
    }
    std::vector<std::pair<int, double>> warm_fixed;
    for (const ChainLink& l : links) {
      warm_fixed.emplace_back(
          l.waypoint, KktEstimate(qp, res.best_path, l.waypoint, l.face, size));
    }
    if (sigma[branch] >= 0) {
      queue.push(Pending{at_node, sigma, cur.cuts, proof.lambda, proof.shift,
                         proof.bound, warm_fixed});
      continue;
    }
    res.tree[at_node].branch = branch;
    for (int f = 0; f < faces; ++f) {
      const int id = static_cast<int>(res.tree.size());
      res.tree.push_back(TreeNode{at_node, branch, f, -1, {}, false, {}});
      res.tree[at_node].children.push_back(id);
      Pending child{id,          sigma,       cur.cuts,  proof.lambda,
                    proof.shift, proof.bound, warm_fixed};
      child.sigma[branch] = f;
      child.lambda[branch] = 0.0;
      child.warm_new.emplace_back(
          branch, KktEstimate(qp, res.best_path, branch, f, size));
      const double energy = threshold();
      if (BallExcludes(qp, branch, f, energy)) {
        res.leaves.push_back(
            Leaf{id, {}, {}, Eigen::VectorXd(), 0.0, energy, branch});
        continue;
      }
      queue.push(std::move(child));
    }
  }
  // What is left in the queue keeps its parent's proof.
  while (!queue.empty()) {
    close_as_parent(queue.top());
    queue.pop();
  }
  ConcludeSearch(options.tol, stuck, stuck_reason, &res);
  res.wall_time_ms = 1e3 * elapsed_s();
  res.cpu_time_ms =
      1e3 * static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  return res;
}

}  // namespace bladepath::certify
