// The inscribed-solid bound of thin elliptic cones (inscribed_cone.h): the
// containment check accepts the built solids and rejects enlarged ones;
// sampled points of the inscribed solid lie in the cone; the inscribed bound
// is never above a feasible path of random thin cones; on a committed open
// cone it beats the direct search at the same node budget; its certificate
// checks and tampered ones do not; the stall rule that hands a search over.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "problems/certify/certificate.h"
#include "problems/certify/check.h"
#include "problems/certify/inscribed_cone.h"
#include "problems/certify/polish.h"
#include "tests/problems/certify/certify_sweep.h"
#include "tests/test_util.h"

namespace bladepath::certify {
namespace {

Problem OpenCone() {
  return LoadProblem(
      testing::SourcePath("tests/data/certify/s1-cone11-outside.json"));
}

std::vector<QuadricCoefficients> Faces(const Problem& p) {
  QuadricPath qp;
  std::string why;
  EXPECT_TRUE(ToQuadricPath(p, &qp, &why)) << why;
  return qp.faces;
}

// x rounded up to 19 significant bits (the builder's coefficient width, so
// that the tampered face stays exactly homogeneous).
double Round19Up(double x) {
  int e = 0;
  const double m = std::frexp(x, &e);
  return std::ldexp(std::ceil(std::ldexp(m, 19)), e - 19);
}

// Face m's disk at w = 1 grown so that its radius^2 gains `rel` of its
// A_zz, the coefficients kept exactly those of a cone through the apex.
void Enlarge(QuadricCoefficients* q, double h, double rel) {
  const double g = Round19Up(q->A(2, 2) * (1 + rel));
  q->A(2, 2) = g;
  q->b[2] = -2 * g * h;
  q->c = g * h * h;
}

// A thin cone of scripts/cross_check.py's family, ends on its side.
Problem RandomThinCone(std::mt19937* rng, int index) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double a = 0.3 + 0.7 * u(*rng), b = 0.05 + 0.25 * u(*rng);
  const double h = 4 + 4 * u(*rng);
  const double f0 = -M_PI + 2 * M_PI * u(*rng), f1 = f0 + 0.5 + 2.5 * u(*rng);
  const auto pt = [&](double phi, double z) {
    const double s = 1 - z / h;
    return nlohmann::json{a * s * std::cos(phi), b * s * std::sin(phi), z};
  };
  const nlohmann::json j = {
      {"name", "thin-cone-" + std::to_string(index)},
      {"solid",
       {{"type", "elliptic_cone"},
        {"semi_axis_a", a},
        {"semi_axis_b", b},
        {"apex_z", h},
        {"z_min", 0.0},
        {"z_max", 3.5}}},
      {"start", pt(f0, 0.1 + 0.9 * u(*rng))},
      {"goal", pt(f1, 2.0 + 1.4 * u(*rng))},
      {"waypoints", 8 + static_cast<int>(8 * u(*rng))},
      {"feasibility", index % 2 ? "on_surface" : "outside"}};
  return ParseProblem(j);
}

TEST(CertifyInscribed, ContainmentAcceptsTheBuiltSolidAndRejectsAnEnlargedArc) {
  const std::vector<QuadricCoefficients> cone = Faces(OpenCone());
  struct Kind {
    double delta;
    int arcs;
    size_t faces;
  };
  for (const Kind& kind :
       {Kind{0.0, 0, 4}, Kind{0.2, 0, 8}, Kind{0.4, 0, 8}, Kind{0.7, 0, 8},
        Kind{1.0, 0, 8}, Kind{0, 8, 18}, Kind{0, 12, 26}, Kind{0, 16, 34}}) {
    const double delta = kind.delta;
    InscribedSolid s;
    std::string why;
    ASSERT_TRUE(BuildInscribedCone(cone, delta, kind.arcs, &s, &why))
        << delta << " " << kind.arcs << why;
    EXPECT_EQ(s.faces.size(), kind.faces);
    EXPECT_TRUE(CheckInscribed(cone, s, &why)) << why;
    // Arcs grown by 1e-5 of A_zz (their top rises by about 1e-5 of the
    // semi-axis b, beyond the check's margin of 5e-7 and rounding) leave
    // the cone's section; shrunk, they stay inside.
    for (int arc : {0, 1}) {
      InscribedSolid grown = s, shrunk = s;
      Enlarge(&grown.faces[arc], s.apex_z, 1e-5);
      Enlarge(&shrunk.faces[arc], s.apex_z, -1e-3);
      EXPECT_FALSE(CheckInscribed(cone, grown, &why))
          << delta << " " << kind.arcs;
      EXPECT_NE(why.find("reaches the cone's section"), std::string::npos)
          << why;
      EXPECT_TRUE(CheckInscribed(cone, shrunk, &why)) << why;
    }
    // A level above the cone's section somewhere between the caps.
    InscribedSolid high = s;
    high.level *= 1 + 1e-4;
    EXPECT_FALSE(CheckInscribed(cone, high, &why));
    // An apex moved: the faces are no longer cones through it.
    InscribedSolid moved = s;
    moved.apex_z = std::nextafter(s.apex_z, 10.0);
    EXPECT_FALSE(CheckInscribed(cone, moved, &why));
    EXPECT_NE(why.find("apex"), std::string::npos) << why;
    // A cap changed.
    InscribedSolid capped = s;
    capped.faces.back().c += 0.1;
    EXPECT_FALSE(CheckInscribed(cone, capped, &why));
  }
}

// The straight line from start to goal with each point scaled about the
// cone's axis onto its side: a path that runs on the cone.
Path PathOnTheSide(const Problem& p) {
  // A copy: Faces returns a temporary.
  const QuadricCoefficients side = Faces(p)[0];
  Path path(p.num_waypoints, 3);
  for (int i = 0; i < p.num_waypoints; ++i) {
    const double t = static_cast<double>(i) / (p.num_waypoints - 1);
    const Vec3 x = (1 - t) * p.start + t * p.goal;
    const double q = (side.A(2, 2) * x.z() + side.b[2]) * x.z() + side.c;
    const double r2 =
        -side.A(0, 0) * x.x() * x.x() - side.A(1, 1) * x.y() * x.y();
    const double k = std::sqrt(q / r2);
    path.row(i) << k * x.x(), k * x.y(), x.z();
  }
  return path;
}

// The k-th test solid of `real`: every third one of secant arcs (the kinds
// of kInscribedArcKinds in turn, refined ones about PathOnTheSide), else
// one arc cut off at kInscribedDeltas[k % 6].
bool NthInscribed(const Problem& real, int k, InscribedSolid* s) {
  std::string why;
  bool ok = false;
  if (k % 3 == 2) {
    const InscribedArcKind& a =
        kInscribedArcKinds[k / 3 % std::size(kInscribedArcKinds)];
    ok = a.pieces > 0 ? BuildRefinedArcs(Faces(real), a.arcs,
                                         PathOnTheSide(real), a.pieces, s, &why)
                      : BuildInscribedCone(Faces(real), 0.0, a.arcs, s, &why);
  } else {
    ok = BuildInscribedCone(Faces(real), kInscribedDeltas[k % 6], 0, s, &why);
  }
  EXPECT_TRUE(ok) << real.name << " " << k << " " << why;
  return ok;
}

// Refined arcs split the spans the path runs along and only those: a path
// on the side adds pieces - 1 arcs per span it touches (the same spans for
// every count of pieces), a path far off the cone none; an arc grown by
// 1e-5 of its A_zz fails the containment check.
TEST(CertifyInscribed, RefinedArcsSplitTheSpansAlongThePath) {
  const Problem p = OpenCone();
  const std::vector<QuadricCoefficients> cone = Faces(p);
  const Path on = PathOnTheSide(p);
  std::string why;
  InscribedSolid even, two, four, far;
  ASSERT_TRUE(BuildInscribedCone(cone, 0.0, 8, &even, &why)) << why;
  ASSERT_TRUE(BuildRefinedArcs(cone, 8, on, 2, &two, &why)) << why;
  ASSERT_TRUE(BuildRefinedArcs(cone, 8, on, 4, &four, &why)) << why;
  Path off = on;
  off.leftCols(2) *= 2.0;  // twice the cone's radius at every height
  ASSERT_TRUE(BuildRefinedArcs(cone, 8, off, 4, &far, &why)) << why;
  // The count TryInscribed orders the solids by, without building them.
  EXPECT_EQ(RefinedArcFaces(cone, 8, on, 2),
            static_cast<int>(two.faces.size()));
  EXPECT_EQ(RefinedArcFaces(cone, 8, on, 4),
            static_cast<int>(four.faces.size()));
  EXPECT_EQ(RefinedArcFaces(cone, 8, off, 4),
            static_cast<int>(even.faces.size()));
  EXPECT_EQ(RefinedArcFaces(cone, 8, on, 0), -1);
  const long spans = static_cast<long>(two.faces.size() - even.faces.size());
  EXPECT_GE(spans, 1);
  EXPECT_EQ(four.faces.size() - even.faces.size(), 3 * spans);
  ASSERT_EQ(far.faces.size(), even.faces.size());
  for (size_t m = 0; m < even.faces.size(); ++m) {
    EXPECT_EQ(far.faces[m].A, even.faces[m].A) << m;  // the same solid
  }
  // Built means checked (the builder runs CheckInscribed); two of the upper
  // side's arcs grown leave the cone.
  for (size_t m : {size_t{0}, (four.faces.size() - 2) / 4}) {
    InscribedSolid grown = four;
    Enlarge(&grown.faces[m], four.apex_z, 1e-5);
    EXPECT_FALSE(CheckInscribed(cone, grown, &why)) << m;
  }
  EXPECT_FALSE(BuildRefinedArcs(cone, 1, on, 2, &far, &why));
  EXPECT_FALSE(BuildRefinedArcs(cone, 8, on, 0, &far, &why));
}

TEST(CertifyInscribed, SampledPointsOfTheInscribedSolidLieInTheCone) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 12; ++k) {
    const Problem real = RandomThinCone(&rng, k);
    InscribedSolid s;
    ASSERT_TRUE(NthInscribed(real, k, &s));
    const Problem inner = InscribedProblem(real, s);
    const BoundingBox& box = real.solid->bounding_box();
    int inside = 0;
    for (int i = 0; i < 20000; ++i) {
      const Vec3 x =
          box.min +
          Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.max - box.min);
      if (!inner.solid->Inside(x)) continue;
      ++inside;
      EXPECT_TRUE(real.solid->Inside(x)) << real.name << " " << x.transpose();
    }
    EXPECT_GT(inside, 1000) << real.name;  // the samples reach the solid
  }
}

TEST(CertifyInscribed, BoundIsNeverAboveAFeasiblePathOfRandomThinCones) {
  std::mt19937 rng(5);
  for (int k = 0; k < 8; ++k) {
    const Problem real = RandomThinCone(&rng, k);
    InscribedSolid s;
    ASSERT_TRUE(NthInscribed(real, k, &s));
    BranchBoundOptions o;
    o.max_time_s = 600;  // the node limit is the limit
    o.max_nodes = 400;
    const BranchBoundResult inner =
        BranchAndBound(InscribedProblem(real, s), o);
    ASSERT_TRUE(std::isfinite(inner.lower_bound)) << real.name;
    // Feasible paths of the cone: random, about the inscribed optimum moved
    // onto the cone, those polished to local optima, and Ipopt's solves
    // from them (multi-start local solves).
    int tried = 0;
    for (const Path& p :
         sweep::FeasiblePaths(real, inner.best_path, &rng, 12)) {
      std::vector<Path> candidates = {p};
      Path polished;
      double e = 0;
      if (PolishPath(real, p, PathEnergy(p), &polished, &e)) {
        candidates.push_back(polished);
      }
      const SolveResult ipopt = testing::SolveWith("ipopt", real, {}, p);
      if (ipopt.waypoints.rows() == real.num_waypoints) {
        candidates.push_back(ipopt.waypoints);
      }
      for (const Path& c : candidates) {
        const Metrics m = ComputeMetrics(*real.solid, c);
        const double off = real.feasibility == Feasibility::kOnSurface
                               ? m.max_surface_gap
                               : m.max_penetration;
        if (off > 1e-9) continue;  // not feasible: no claim
        ++tried;
        EXPECT_LE(inner.lower_bound, m.energy + sweep::Slack(real, c))
            << real.name;
      }
    }
    EXPECT_GT(tried, 4) << real.name;
  }
}

TEST(CertifyInscribed, BeatsTheDirectSearchAtTheSameNodeBudget) {
  const Problem p = OpenCone();
  BranchBoundOptions o;
  o.max_time_s = 600;  // the node limit is the limit
  o.max_nodes = 600;
  const BranchBoundResult direct = BranchAndBound(p, o);
  ASSERT_EQ(direct.status, CertifyStatus::kTimeLimit);
  const CertifyResult r = Certify(p, o);
  EXPECT_EQ(r.method, "inscribed_solid");
  EXPECT_EQ(r.lower_bound, r.inscribed_lower_bound);
  // The direct search's gap here is about 15 %, the inscribed one's < 1 %.
  EXPECT_GT(r.lower_bound, direct.lower_bound);
  EXPECT_LT((r.upper_bound - r.lower_bound) / r.upper_bound, 0.01);
  EXPECT_LE(r.lower_bound, r.upper_bound);
  // Its certificate checks, to the same bound.
  const CheckResult k = CheckCertificate(r.certificate);
  ASSERT_TRUE(k.valid) << k.reason;
  EXPECT_EQ(k.lower_bound, r.lower_bound);

  // Tampered: an arc moved outwards, exactly homogeneous still.
  nlohmann::json c = r.certificate;
  nlohmann::json& face = c["inscribed"]["faces"][0];
  QuadricCoefficients q;
  q.A(2, 2) = face["A"][2][2].get<double>();
  Enlarge(&q, c["inscribed"]["apex_z"].get<double>(), 1e-4);
  face["A"][2][2] = q.A(2, 2);
  face["b"][2] = q.b[2];
  face["c"] = q.c;
  CheckResult t = CheckCertificate(c);
  EXPECT_FALSE(t.valid);
  EXPECT_NE(t.reason.find("inscribed solid"), std::string::npos) << t.reason;
  // An inner leaf's bound raised.
  c = r.certificate;
  for (nlohmann::json& leaf : c["inscribed"]["leaves"]) {
    if (!leaf.contains("kind")) {
      leaf["bound"] = leaf["bound"].get<double>() * 1.01;
      break;
    }
  }
  EXPECT_FALSE(CheckCertificate(c).valid);
  // A claim above what the inner proof proves.
  c = r.certificate;
  c["claimed_lower_bound"] = r.upper_bound;
  EXPECT_FALSE(CheckCertificate(c).valid);
  // The inner proof presented as a proof of the cone itself.
  c = r.certificate;
  c["method"] = "dual_branch_and_bound";
  c["tree"] = c["inscribed"]["tree"];
  c["leaves"] = c["inscribed"]["leaves"];
  EXPECT_FALSE(CheckCertificate(c).valid);
  // The inscribed solid dropped.
  c = r.certificate;
  c.erase("inscribed");
  EXPECT_FALSE(CheckCertificate(c).valid);
}

// A stall rule hands over a search whose gap stays above its gap once its
// share of the time limit has passed, and only such a search; any of several
// rules does: on the open cone the direct search's gap stays near 15 % for
// thousands of nodes.
TEST(CertifyInscribed, StallRuleStopsOnlyASearchWhoseGapStaysOpen) {
  const Problem p = OpenCone();
  BranchBoundOptions o;
  o.max_time_s = 600;
  o.max_nodes = 40;
  o.stall = {{0.0, 1e-2}};
  const BranchBoundResult stalled = BranchAndBound(p, o);
  EXPECT_EQ(stalled.stop, SearchStop::kStalled);
  EXPECT_EQ(stalled.reason, "stalled");
  EXPECT_EQ(stalled.nodes, 1);
  EXPECT_GT((stalled.upper_bound - stalled.lower_bound) / stalled.upper_bound,
            1e-2);
  // Above the search's gap from its first node on, or not yet due.
  o.stall = {{0.0, 0.5}, {0.9, 1e-9}};
  const BranchBoundResult kept = BranchAndBound(p, o);
  EXPECT_EQ(kept.stop, SearchStop::kNodeLimit);
  EXPECT_EQ(kept.reason, "node limit reached");
  EXPECT_EQ(kept.nodes, o.max_nodes);
  o.stall = {{0.9, 1e-9}, {0.0, 0.5}, {0.0, 1e-2}};  // the third one
  EXPECT_EQ(BranchAndBound(p, o).stop, SearchStop::kStalled);
}

}  // namespace
}  // namespace bladepath::certify
