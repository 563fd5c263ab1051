#include "problems/certify/certificate.h"

#include <algorithm>
#include <chrono>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "problems/certify/inscribed_cone.h"
#include "problems/certify/rounding.h"

namespace bladepath::certify {

nlohmann::json MakeCertificate(const Problem& problem,
                               const BranchBoundResult& result) {
  nlohmann::json c;
  c["format"] = kCertificateFormat;
  c["version"] = kCertificateVersion;
  c["method"] = "dual_branch_and_bound";
  c["problem"] = ProblemToJson(problem, /*as_quadrics=*/true);
  c["claimed_lower_bound"] = result.lower_bound;
  // Informational: the checker recomputes everything it relies on.
  c["upper_bound"] = std::isfinite(result.upper_bound)
                         ? nlohmann::json(result.upper_bound)
                         : nlohmann::json(nullptr);
  c["error_model"] = {{"unit_roundoff", kUnitRoundoff},
                      {"cholesky_gamma_k", 16},
                      {"band_half_width", 5},
                      {"underflow_allowance", kUnderflowAllowance}};
  nlohmann::json tree = nlohmann::json::array();
  for (size_t k = 0; k < result.tree.size(); ++k) {
    const TreeNode& n = result.tree[k];
    nlohmann::json node = {
        {"id", k},        {"parent", n.parent}, {"waypoint", n.waypoint},
        {"face", n.face}, {"branch", n.branch}, {"children", n.children}};
    if (n.range) {
      const SpatialSplit& s = n.split;
      node["range"] = {
          {"direction", {s.a[0], s.a[1], s.a[2]}}, {"lo", s.lo}, {"hi", s.hi}};
    }
    if (n.spatial) {
      const SpatialSplit& s = n.split;
      node["split"] = {
          {"direction", {s.a[0], s.a[1], s.a[2]}},
          {"lo", s.lo},
          {"at", s.at},
          {"hi", s.hi},
          {"range_energy", s.from_ball ? nlohmann::json(s.range_energy)
                                       : nlohmann::json(nullptr)}};
    }
    tree.push_back(node);
  }
  c["tree"] = tree;
  nlohmann::json leaves = nlohmann::json::array();
  for (const Leaf& l : result.leaves) {
    if (l.ball_waypoint >= 0) {
      leaves.push_back({{"node", l.node},
                        {"kind", "ball"},
                        {"waypoint", l.ball_waypoint},
                        {"bound", l.bound}});
      continue;
    }
    if (l.polar_face >= 0) {
      leaves.push_back({{"node", l.node},
                        {"kind", "polar"},
                        {"face", l.polar_face},
                        {"bound", l.bound}});
      continue;
    }
    const int m = static_cast<int>(l.sigma.size());
    leaves.push_back({{"node", l.node},
                      {"faces", l.sigma},
                      {"multipliers", std::vector<double>(l.lambda.data(),
                                                          l.lambda.data() + m)},
                      {"cut_multipliers",
                       std::vector<double>(l.lambda.data() + m,
                                           l.lambda.data() + l.lambda.size())},
                      {"shift", l.shift},
                      {"bound", l.bound}});
  }
  c["leaves"] = leaves;
  return c;
}

namespace {

// The branch and bound on the inscribed solids of kInscribedDeltas, each
// with an even part of what is left of `time_s`, then those of
// kInscribedArcKinds in order of their face count, each with all that is
// left (a run that certifies its own optimum ends early): the best proof
// replaces the direct one in `r` where it is higher (bound, method,
// certificate).
void TryInscribed(const Problem& problem, const QuadricPath& qp,
                  const BranchBoundOptions& options, double time_s,
                  bool certificate, CertifyResult* r) {
  std::string why;
  const auto t0 = std::chrono::steady_clock::now();
  struct Kind {
    int faces;
    double delta;
    int arcs;
    int pieces;  // > 0: arcs refined near the incumbent (BuildRefinedArcs)
  };
  std::vector<Kind> kinds;
  for (double d : kInscribedDeltas) kinds.push_back({0, d, 0, 0});
  const int deltas = static_cast<int>(kinds.size());
  for (const InscribedArcKind& a : kInscribedArcKinds) {
    int faces = 2 * a.arcs + 2;
    if (a.pieces > 0) {
      faces = r->best_path.rows() == 0
                  ? -1
                  : RefinedArcFaces(qp.faces, a.arcs, r->best_path, a.pieces);
    }
    if (faces > 0) kinds.push_back({faces, 0.0, a.arcs, a.pieces});
  }
  std::stable_sort(
      kinds.begin() + deltas, kinds.end(),
      [](const Kind& x, const Kind& y) { return x.faces < y.faces; });
  InscribedSolid best_solid;
  BranchBoundResult best;
  for (size_t k = 0; k < kinds.size(); ++k) {
    InscribedSolid s;
    const bool built =
        kinds[k].pieces > 0
            ? BuildRefinedArcs(qp.faces, kinds[k].arcs, r->best_path,
                               kinds[k].pieces, &s, &why)
            : BuildInscribedCone(qp.faces, kinds[k].delta, kinds[k].arcs, &s,
                                 &why);
    if (!built) continue;
    const Problem inner_problem = InscribedProblem(problem, s);
    const double spent =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count();
    const double left = std::max(time_s - spent, 0.0);
    BranchBoundOptions o = options;
    o.max_time_s = static_cast<int>(k) < deltas
                       ? left / (deltas - static_cast<int>(k))
                       : left;
    // A path outside (or on) the cone is outside the inscribed solid.
    if (r->best_path.rows() > 0) o.incumbent = r->best_path;
    BranchBoundResult inner = BranchAndBound(inner_problem, o);
    r->nodes += inner.nodes;
    r->newton_steps += inner.newton_steps;
    r->spatial_splits += inner.spatial_splits;
    r->range_splits += inner.range_splits;
    r->polar_leaves += inner.polar_leaves;
    r->wall_time_ms += inner.wall_time_ms;
    r->cpu_time_ms += inner.cpu_time_ms;
    if (inner.leaves.empty()) continue;
    // A bound above a feasible path of the cone would be a bug, not a proof.
    if (inner.lower_bound > r->upper_bound) {
      throw std::logic_error("inscribed bound above the cone's incumbent");
    }
    if (best.leaves.empty() || inner.lower_bound > best.lower_bound) {
      best = std::move(inner);
      best_solid = std::move(s);
    }
  }
  if (best.leaves.empty()) return;
  r->inscribed_lower_bound = best.lower_bound;
  if (!(best.lower_bound > r->lower_bound)) return;
  r->lower_bound = best.lower_bound;
  r->method = "inscribed_solid";
  const double gap = (r->upper_bound - r->lower_bound) / r->upper_bound;
  if (gap <= options.tol) {
    r->status = CertifyStatus::kCertified;
    r->reason.clear();
  }
  if (certificate) {
    nlohmann::json c = MakeCertificate(problem, *r);
    const nlohmann::json proof =
        MakeCertificate(InscribedProblem(problem, best_solid), best);
    c["method"] = r->method;
    c.erase("tree");
    c.erase("leaves");
    c["inscribed"] = InscribedToJson(best_solid);
    for (const char* key : {"tree", "leaves", "claimed_lower_bound"}) {
      c["inscribed"][key] = proof.at(key);
    }
    r->certificate = c;
  }
}

}  // namespace

CertifyResult Certify(const Problem& problem, const BranchBoundOptions& options,
                      bool certificate) {
  CertifyResult r;
  // Only a search that the inscribed solids can take over stalls.
  QuadricPath qp;
  std::string why;
  const bool cone = problem.solid->type() == "elliptic_cone" &&
                    ToQuadricPath(problem, &qp, &why) &&
                    InscribedConeApplies(qp.faces, &why);
  BranchBoundOptions direct = options;
  if (cone) {
    direct.stall.assign(std::begin(kInscribedStall), std::end(kInscribedStall));
  }
  static_cast<BranchBoundResult&>(r) = BranchAndBound(problem, direct);
  // No method applies where a face is not a quadric (nothing was run).
  r.method = r.tree.empty() ? "none" : "dual_branch_and_bound";
  if (certificate && !r.leaves.empty()) {
    r.certificate = MakeCertificate(problem, r);
  }
  // A search that used all its time leaves the solids none.
  if (cone && r.status == CertifyStatus::kTimeLimit && !r.leaves.empty() &&
      r.stop != SearchStop::kTimeLimit) {
    const double left = options.max_time_s - 1e-3 * r.wall_time_ms;
    TryInscribed(problem, qp, options, std::max(left, 0.0), certificate, &r);
    if (r.status != CertifyStatus::kCertified) {
      r.reason =
          "gap above the tolerance (direct search stalled, then "
          "inscribed solids)";
    }
  }
  return r;
}

}  // namespace bladepath::certify
