// Chains of single-child face branches (problems/certify/chain.h): a
// cylinder at large N certifies in a few dual solves, its bound is the
// closed form, and a chain with a node dropped does not check.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;

constexpr int kWaypoints = 600;
constexpr double kTurn = 0.75 * M_PI;

// A Newton-step budget, not time, so the outcome does not depend on the
// machine's load. Without the polar bound, which closes a cylinder at its
// root (certify_polar_test.cc): the chains are the subject here.
BranchBoundOptions Budget(double tol) {
  BranchBoundOptions options;
  options.tol = tol;
  options.max_time_s = std::numeric_limits<double>::infinity();
  options.max_newton_steps = 400;
  options.polar = false;
  return options;
}

const CertifyResult& Cylinder() {
  static const CertifyResult r =
      Certify(ParseProblem(CylinderProblemJson(0.95, kTurn, 2.0, kWaypoints)),
              Budget(1e-12));
  return r;
}

TEST(CertifyChain, LargeCylinderEqualsTheClosedForm) {
  const double e = CylinderOptimalEnergy(0.95, kTurn, 2.0, kWaypoints);
  for (const char* mode : {"outside", "on_surface"}) {
    const Problem p =
        ParseProblem(CylinderProblemJson(0.95, kTurn, 2.0, kWaypoints, mode));
    const CertifyResult r = Certify(p, Budget(1e-6));
    ASSERT_EQ(r.status, CertifyStatus::kCertified) << mode << ": " << r.reason;
    EXPECT_LE((r.upper_bound - r.lower_bound) / r.upper_bound, 1e-6) << mode;
    EXPECT_LE(r.lower_bound, e) << mode;
    // One waypoint per node would take N nodes.
    EXPECT_LE(r.nodes, 10) << mode;
    const CheckResult k = CheckCertificate(r.certificate);
    ASSERT_TRUE(k.valid) << mode << ": " << k.reason;
    EXPECT_EQ(k.lower_bound, r.lower_bound) << mode;
  }
  const CertifyResult& r = Cylinder();
  ASSERT_EQ(r.status, CertifyStatus::kCertified) << r.reason;
  EXPECT_LE(r.lower_bound, e);
  EXPECT_NEAR(r.lower_bound, e, 1e-10 * e);
  const CheckResult k = CheckCertificate(r.certificate);
  ASSERT_TRUE(k.valid) << k.reason;
  EXPECT_EQ(k.lower_bound, r.lower_bound);
}

// Without the incumbent's multipliers a long chain is kept where one dual
// ascent at its end (matrix-free above 400 rows) closes it: still a few
// nodes, not one per waypoint, and the certificate checks.
TEST(CertifyChain, AscentClosesALongChainsEnd) {
  const double e = CylinderOptimalEnergy(0.95, kTurn, 2.0, kWaypoints);
  for (const char* mode : {"outside", "on_surface"}) {
    const Problem p =
        ParseProblem(CylinderProblemJson(0.95, kTurn, 2.0, kWaypoints, mode));
    BranchBoundOptions options = Budget(1e-6);
    options.incumbent_proof = false;
    const CertifyResult r = Certify(p, options);
    ASSERT_EQ(r.status, CertifyStatus::kCertified) << mode << ": " << r.reason;
    EXPECT_LE(r.lower_bound, e) << mode;
    EXPECT_LE(r.nodes, 10) << mode;
    const CheckResult k = CheckCertificate(r.certificate);
    ASSERT_TRUE(k.valid) << mode << ": " << k.reason;
    EXPECT_EQ(k.lower_bound, r.lower_bound) << mode;
  }
}

// Whether node id is proven by a ball leaf.
bool IsBallLeaf(const nlohmann::json& c, int id) {
  for (const nlohmann::json& leaf : c["leaves"]) {
    if (leaf["node"].get<int>() == id) return leaf.contains("kind");
  }
  return false;
}

// The certificate with internal node k spliced out: its open child takes
// its place under k's parent, its ball children and their leaves go, and
// the ids are renumbered.
nlohmann::json Splice(const nlohmann::json& c, int k) {
  const nlohmann::json& tree = c["tree"];
  const int count = static_cast<int>(tree.size());
  std::vector<bool> drop(count, false);
  drop[k] = true;
  int open = -1;
  for (const nlohmann::json& ch : tree[k]["children"]) {
    const int id = ch.get<int>();
    if (!IsBallLeaf(c, id)) {
      open = id;
    } else {
      drop[id] = true;
    }
  }
  EXPECT_GE(open, 0);
  std::vector<int> id_of(count, -1);
  int next = 0;
  for (int i = 0; i < count; ++i) {
    if (!drop[i]) id_of[i] = next++;
  }
  const int parent = tree[k]["parent"].get<int>();
  nlohmann::json out = c;
  out["tree"] = nlohmann::json::array();
  for (int i = 0; i < count; ++i) {
    if (drop[i]) continue;
    nlohmann::json n = tree[i];
    n["id"] = id_of[i];
    int p = n["parent"].get<int>();
    if (i == open) p = parent;
    n["parent"] = p < 0 ? -1 : id_of[p];
    if (i == open) n["waypoint"] = tree[k]["waypoint"];
    nlohmann::json children = nlohmann::json::array();
    for (const nlohmann::json& ch : n["children"]) {
      const int id = ch.get<int>() == k ? open : ch.get<int>();
      children.push_back(id_of[id]);
    }
    n["children"] = children;
    out["tree"].push_back(n);
  }
  out["leaves"] = nlohmann::json::array();
  for (const nlohmann::json& leaf : c["leaves"]) {
    const int node = leaf["node"].get<int>();
    if (drop[node]) continue;
    nlohmann::json l = leaf;
    l["node"] = id_of[node];
    out["leaves"].push_back(l);
  }
  return out;
}

// The chain's internal nodes: branched, one child branched or a dual leaf,
// the others ball leaves.
std::vector<int> ChainNodes(const nlohmann::json& c) {
  std::vector<int> chain;
  const nlohmann::json& tree = c["tree"];
  for (size_t k = 1; k < tree.size(); ++k) {
    if (tree[k]["branch"].get<int>() >= 0 && !tree[k].contains("split") &&
        !tree[k].contains("range")) {
      chain.push_back(static_cast<int>(k));
    }
  }
  return chain;
}

// Rejected, for the reason expected (not a malformed tamper).
void ExpectRejected(const nlohmann::json& c, const std::string& why, int k) {
  const CheckResult r = CheckCertificate(c);
  EXPECT_FALSE(r.valid) << "node " << k;
  EXPECT_NE(r.reason.find(why), std::string::npos)
      << "node " << k << ": " << r.reason;
}

TEST(CertifyChain, RejectsAChainWithANodeDropped) {
  const CertifyResult& r = Cylinder();
  ASSERT_EQ(r.status, CertifyStatus::kCertified) << r.reason;
  const nlohmann::json& c = r.certificate;
  const std::vector<int> chain = ChainNodes(c);
  ASSERT_GE(chain.size(), static_cast<size_t>(kWaypoints / 2));
  for (const size_t at : {size_t{0}, chain.size() / 2, chain.size() - 1}) {
    const int k = chain[at];
    // The splice itself keeps a consistent tree: the leaf's faces then fix
    // a waypoint the tree no longer does.
    const nlohmann::json spliced = Splice(c, k);
    ExpectRejected(spliced, "faces differ from the tree's assignment", k);
    // Its face dropped from the leaf too: the leaf's multipliers then
    // prove another bound than the one recorded.
    const int w = c["tree"][k]["branch"].get<int>();
    nlohmann::json loose = spliced;
    for (nlohmann::json& leaf : loose["leaves"]) {
      if (leaf.contains("kind")) continue;
      leaf["faces"][w] = -1;
      leaf["multipliers"][w] = 0.0;
    }
    ExpectRejected(loose, "differs from the recorded", k);
    // A ball child of a chain node lost (with its leaf): that node no
    // longer has one child per face.
    nlohmann::json lost = c;
    nlohmann::json& children = lost["tree"][k]["children"];
    for (size_t j = 0; j < children.size(); ++j) {
      const int id = children[j].get<int>();
      if (!IsBallLeaf(c, id)) continue;
      children.erase(j);
      break;
    }
    ExpectRejected(lost, "not one per face", k);
  }
  // The untouched certificate checks (the tampering above is what fails).
  EXPECT_TRUE(CheckCertificate(c).valid);
}

}  // namespace
}  // namespace bladepath::certify
