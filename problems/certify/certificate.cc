#include "problems/certify/certificate.h"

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

CertifyResult Certify(const Problem& problem, const BranchBoundOptions& options,
                      bool certificate) {
  CertifyResult r;
  static_cast<BranchBoundResult&>(r) = BranchAndBound(problem, options);
  // No method applies where a face is not a quadric (nothing was run).
  r.method = r.tree.empty() ? "none" : "dual_branch_and_bound";
  if (certificate && !r.leaves.empty()) {
    r.certificate = MakeCertificate(problem, r);
  }
  return r;
}

}  // namespace bladepath::certify
