// Range splits (problems/certify/range.h): the range a node's own
// Lagrangian gives a waypoint holds every feasible path of the node below
// the target energy, and a tampered range split is rejected by the checker.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/certify/range.h"
#include "problems/metrics.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

using bladepath::testing::CylinderProblemJson;

constexpr double kRadius = 0.95;
constexpr double kTheta = 0.8 * M_PI;  // under pi: the dual is tight
constexpr double kDz = 2.0;
constexpr int kWaypoints = 22;

// The helix of the optimum with its angles and heights perturbed by smooth
// bumps of up to `scale` and noise, on the side face; outside, also moved
// radially outwards.
Path PerturbedHelix(const Problem& p, double scale, bool outside,
                    std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = kWaypoints - 1;
  double bump[5];
  for (double& b : bump) b = scale * u(*rng);
  bump[4] = std::abs(bump[4]);
  Path path(kWaypoints, 3);
  for (int k = 0; k <= n; ++k) {
    double theta = kTheta * k / n;
    double z = 0.5 + kDz * k / n;
    double r = kRadius;
    if (k > 0 && k < n) {
      // Smooth bumps (which move a waypoint far at little energy) and noise.
      const double s = std::sin(M_PI * k / n), s2 = std::sin(2 * M_PI * k / n);
      theta += bump[0] * s + bump[1] * s2 + 0.1 * scale * u(*rng);
      z += bump[2] * s + bump[3] * s2 + 0.1 * scale * u(*rng);
      if (outside) r += bump[4] * s + 0.1 * scale * std::abs(u(*rng));
    }
    path.row(k) << r * std::cos(theta), r * std::sin(theta), z;
  }
  path.row(0) = p.start.transpose();
  path.row(n) = p.goal.transpose();
  return path;
}

// Every waypoint on the side face (face 0), its dual maximised.
struct SideNode {
  Problem problem;
  QuadricPath qp;
  Assignment sigma;
  DualResult dual;
};

SideNode MakeSideNode(const std::string& mode) {
  SideNode s;
  s.problem =
      ParseProblem(CylinderProblemJson(kRadius, kTheta, kDz, kWaypoints, mode));
  std::string why;
  EXPECT_TRUE(ToQuadricPath(s.problem, &s.qp, &why)) << why;
  s.sigma.assign(s.qp.num_free, 0);
  s.dual = MaximiseDual(s.qp, s.sigma, {}, Eigen::VectorXd());
  EXPECT_TRUE(s.dual.sound.valid) << s.dual.sound.reason;
  return s;
}

TEST(CertifyRange, FeasiblePathsBelowTheTargetStayInTheRanges) {
  std::mt19937 rng(26);
  for (const std::string mode : {"on_surface", "outside"}) {
    const SideNode node = MakeSideNode(mode);
    const double optimum =
        CylinderOptimalEnergy(kRadius, kTheta, kDz, kWaypoints);
    const double target = optimum * (1.0 + 1e-3);
    std::vector<RangeSplit> ranges;
    for (const int w : {0, 5, 10, 15, 19}) {
      for (const Vec3& dir : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1),
                              Vec3(0.6, -0.3, 0.74)}) {
        Vec3 a;
        ASSERT_TRUE(GridDirection(dir, &a));
        RangeSplit rs;
        ASSERT_TRUE(LagrangianRange(node.qp, node.sigma, {}, node.dual.lambda,
                                    node.dual.sound.shift, target, w, a, &rs))
            << mode << " " << w;
        EXPECT_GE(rs.bound[0], target);
        EXPECT_GE(rs.bound[1], target);
        ranges.push_back(rs);
      }
    }
    // Near the optimum the ranges are far narrower than the part.
    double narrowest = 1e300;
    for (const RangeSplit& rs : ranges) {
      narrowest = std::min(narrowest, rs.cut.hi - rs.cut.lo);
    }
    EXPECT_LT(narrowest, 0.2 * kRadius) << mode;
    int below = 0, beyond = 0;
    double closest_to_edge = 0.0;  // of |a.p - centre| / half-width
    for (int trial = 0; trial < 3000; ++trial) {
      const double scale = std::pow(10.0, -4.0 + 3.0 * (trial % 100) / 100.0);
      const Path path =
          PerturbedHelix(node.problem, scale, mode == "outside", &rng);
      const double e = PathEnergy(path);
      for (const RangeSplit& rs : ranges) {
        const Cut& c = rs.cut;
        const double v = c.a.dot(path.row(c.waypoint + 1).transpose());
        if (e <= target) {
          EXPECT_GE(v, c.lo) << mode << " energy " << e;
          EXPECT_LE(v, c.hi) << mode << " energy " << e;
          closest_to_edge =
              std::max(closest_to_edge, std::abs(v - 0.5 * (c.lo + c.hi)) /
                                            (0.5 * (c.hi - c.lo)));
        }
        // The half-spaces' proofs: a path there is at least their bound.
        if (v <= c.lo) {
          EXPECT_GE(e, rs.bound[0]);
          ++beyond;
        }
        if (v >= c.hi) {
          EXPECT_GE(e, rs.bound[1]);
          ++beyond;
        }
      }
      below += e <= target;
    }
    // The samples reach both sides of the target and near a range's edge.
    EXPECT_GT(below, 100) << mode;
    EXPECT_GT(beyond, 100) << mode;
    EXPECT_GT(closest_to_edge, 0.3) << mode;
  }
}

// A certificate of one range split at the root (multipliers 0: L = E), its
// half-spaces proven, the slab keeping the root's proof.
nlohmann::json RangeCertificate() {
  const Problem p = ParseProblem(
      CylinderProblemJson(kRadius, kTheta, kDz, kWaypoints, "on_surface"));
  QuadricPath qp;
  std::string why;
  EXPECT_TRUE(ToQuadricPath(p, &qp, &why));
  const int m = qp.num_free;
  const Assignment root(m, -1);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m);
  const SoundBound slab = VerifyBound(qp, root, zero);
  EXPECT_TRUE(slab.valid) << slab.reason;
  const double target = CylinderOptimalEnergy(kRadius, kTheta, kDz, kWaypoints);
  Vec3 a;
  EXPECT_TRUE(GridDirection(Vec3(0.0, 1.0, 0.2), &a));
  RangeSplit rs;
  EXPECT_TRUE(
      LagrangianRange(qp, root, {}, zero, slab.shift, target, 10, a, &rs));
  BranchBoundResult r;
  r.tree.resize(4);
  r.tree[0].branch = 10;
  r.tree[0].range = true;
  r.tree[0].children = {1, 2, 3};
  r.tree[0].split.waypoint = 10;
  r.tree[0].split.a = a;
  r.tree[0].split.lo = rs.cut.lo;
  r.tree[0].split.hi = rs.cut.hi;
  for (int k = 1; k <= 3; ++k) {
    r.tree[k].parent = 0;
    r.tree[k].waypoint = 10;
  }
  Eigen::VectorXd with_slab = Eigen::VectorXd::Zero(m + 1);
  r.leaves.push_back(Leaf{1,
                          root,
                          {RangeHalfSpace(rs.cut, -1)},
                          rs.lambda[0],
                          rs.shift[0],
                          rs.bound[0]});
  r.leaves.push_back(
      Leaf{2, root, {rs.cut}, with_slab, slab.shift, slab.bound});
  r.leaves.push_back(Leaf{3,
                          root,
                          {RangeHalfSpace(rs.cut, 1)},
                          rs.lambda[1],
                          rs.shift[1],
                          rs.bound[1]});
  r.lower_bound = slab.bound;
  r.upper_bound = target;
  return MakeCertificate(p, r);
}

TEST(CertifyRange, CheckerVerifiesARangeSplitAndRejectsTampering) {
  const nlohmann::json c = nlohmann::json::parse(RangeCertificate().dump());
  const CheckResult ok = CheckCertificate(c);
  ASSERT_TRUE(ok.valid) << ok.reason;
  EXPECT_EQ(ok.leaves, 3);
  const nlohmann::json& range = c["tree"][0]["range"];
  const double lo = range["lo"].get<double>();
  const double hi = range["hi"].get<double>();
  const double width = hi - lo;
  auto rejects = [&](const std::function<void(nlohmann::json*)>& tamper,
                     const std::string& what) {
    nlohmann::json bad = c;
    tamper(&bad);
    const CheckResult k = CheckCertificate(bad);
    EXPECT_FALSE(k.valid) << what;
  };
  // A narrower or shifted range (its half-spaces' proofs no longer match).
  rejects(
      [&](nlohmann::json* b) {
        (*b)["tree"][0]["range"]["hi"] = hi - 0.25 * width;
      },
      "hi moved in");
  rejects(
      [&](nlohmann::json* b) {
        (*b)["tree"][0]["range"]["lo"] = lo + 0.25 * width;
      },
      "lo moved in");
  rejects(
      [&](nlohmann::json* b) {
        (*b)["tree"][0]["range"]["direction"][1] =
            range["direction"][1].get<double>() * 0.5;
      },
      "direction changed");
  // A half-space's multiplier changed, or its bound raised.
  rejects(
      [&](nlohmann::json* b) {
        nlohmann::json& m = (*b)["leaves"][2]["cut_multipliers"][0];
        m = m.get<double>() * 1.5;
      },
      "multiplier changed");
  rejects(
      [&](nlohmann::json* b) {
        nlohmann::json& v = (*b)["leaves"][0]["bound"];
        v = v.get<double>() * 1.01;
      },
      "bound raised");
  // A half-space dropped: its leaf, or its child.
  rejects([&](nlohmann::json* b) { (*b)["leaves"].erase(2); }, "leaf dropped");
  rejects(
      [&](nlohmann::json* b) {
        (*b)["tree"][0]["children"] = {1, 2};
      },
      "child dropped");
  rejects(
      [&](nlohmann::json* b) {
        (*b)["tree"][0]["children"] = {2, 2, 3};
      },
      "slab listed twice");
  // The slab's proof claimed for a half-space (the wrong cut side).
  rejects(
      [&](nlohmann::json* b) {
        std::swap((*b)["tree"][0]["children"][0],
                  (*b)["tree"][0]["children"][1]);
      },
      "sides swapped");
  // A claim above what the leaves prove.
  rejects(
      [&](nlohmann::json* b) {
        (*b)["claimed_lower_bound"] = (*b)["leaves"][0]["bound"];
      },
      "claim inflated");
}

}  // namespace
}  // namespace bladepath::certify
