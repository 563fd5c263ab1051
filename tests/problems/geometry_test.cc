// The constraint layer: face derivatives, curvatures, projections, distances.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "problems/face.h"
#include "problems/metrics.h"
#include "problems/problem.h"
#include "problems/solid.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

std::vector<std::string> kDefaultParts = {"root", "middle", "tip"};

Problem LoadPart(const std::string& part) {
  return LoadProblem(testing::SourcePath("problems/" + part + ".json"));
}

// Central differences of F and grad F at points spread over the box.
TEST(FaceDerivatives, GradientAndHessianMatchCentralDifferences) {
  std::mt19937 rng(7);
  for (const std::string& part : kDefaultParts) {
    const Problem problem = LoadPart(part);
    const Solid& solid = *problem.solid;
    const BoundingBox& box = solid.bounding_box();
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int m = 0; m < solid.num_faces(); ++m) {
      const Face& f = solid.face(m);
      for (int trial = 0; trial < 20; ++trial) {
        const Vec3 p =
            box.min +
            Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.max - box.min);
        const double h = 1e-5;
        const Vec3 g = f.Gradient(p);
        const Mat3 hess = f.Hessian(p);
        for (int i = 0; i < 3; ++i) {
          const Vec3 e = h * Vec3::Unit(i);
          const double fd = (f.Value(p + e) - f.Value(p - e)) / (2 * h);
          EXPECT_NEAR(g[i], fd, 1e-7 * (1 + std::abs(g[i])))
              << part << " " << f.name();
          const Vec3 gd = (f.Gradient(p + e) - f.Gradient(p - e)) / (2 * h);
          for (int j = 0; j < 3; ++j) {
            EXPECT_NEAR(hess(j, i), gd[j], 1e-6 * (1 + std::abs(gd[j])));
          }
        }
      }
    }
  }
}

TEST(FaceDerivatives, TemplatedEvaluateMatchesValue) {
  const Problem problem = LoadPart("tip");
  const auto* face = dynamic_cast<const QuadricFace*>(&problem.solid->face(0));
  ASSERT_NE(face, nullptr);
  const Vec3 p(0.1, -0.02, 1.3);
  EXPECT_DOUBLE_EQ(face->Evaluate(p.data()), face->Value(p));
}

TEST(QuadricFace, RejectsDegenerateFace) {
  QuadricCoefficients q;
  q.c = 1.0;
  EXPECT_THROW(QuadricFace("flat", q), InputError);
}

TEST(Curvature, CylinderHasZeroAndInverseRadius) {
  const Problem problem =
      LoadProblem(testing::SourcePath("problems/root.json"));
  const double r = problem.solid->parameters()["radius"];
  const Face& side = problem.solid->face(0);
  for (double t : {0.0, 0.7, 2.0, -2.9}) {
    const Vec3 p(r * std::cos(t), r * std::sin(t), 1.0);
    const Eigen::Vector2d k = PrincipalCurvatures(side, p);
    EXPECT_NEAR(k[0], 0.0, 1e-12);
    EXPECT_NEAR(k[1], 1.0 / r, 1e-12);
  }
  const CurvatureRange& range = problem.solid->FaceCurvatureRange(0);
  EXPECT_NEAR(range.k_min, 0.0, 1e-12);
  EXPECT_NEAR(range.k_max, 1.0 / r, 1e-12);
  EXPECT_GT(range.samples, 100);
}

TEST(Curvature, PlaneIsFlat) {
  QuadricCoefficients q;
  q.b = Vec3(1, 2, -0.5);
  q.c = 0.3;
  const QuadricFace plane("plane", q);
  const Eigen::Vector2d k = PrincipalCurvatures(plane, Vec3(0.1, 0.2, 1.0));
  EXPECT_EQ(k[0], 0.0);
  EXPECT_EQ(k[1], 0.0);
}

// Elliptic cone x^2/a^2 + y^2/b^2 = s^2, s = 1 - z/h. At the end of the major
// axis (x = a s, y = 0) the curved principal curvature is that of the section
// ellipse (a s / (b s)^2) times the cosine of the surface's tilt, n . e_x.
TEST(Curvature, EllipticConeMatchesClosedForm) {
  const Problem problem = LoadPart("tip");
  const nlohmann::json& j = problem.solid->parameters();
  const double a = j["semi_axis_a"], b = j["semi_axis_b"], h = j["apex_z"];
  const Face& side = problem.solid->face(0);
  for (double z : {0.0, 1.0, 3.0}) {
    const double s = 1.0 - z / h;
    const Vec3 p(a * s, 0.0, z);
    ASSERT_NEAR(side.Value(p), 0.0, 1e-12);
    const Vec3 n = -side.Gradient(p).normalized();
    const double expected = (a * s) / (b * s * b * s) * n.x();
    const Eigen::Vector2d k = PrincipalCurvatures(side, p);
    EXPECT_NEAR(k[0], 0.0, 1e-9);  // straight rulings
    EXPECT_NEAR(k[1], expected, 1e-9 * expected);
    // End of the minor axis: ellipse curvature b s / (a s)^2.
    const Vec3 q(0.0, b * s, z);
    const Vec3 nq = -side.Gradient(q).normalized();
    const double expected_q = (b * s) / (a * s * a * s) * nq.y();
    EXPECT_NEAR(PrincipalCurvatures(side, q)[1], expected_q, 1e-9 * expected_q);
  }
}

TEST(Curvature, MiddlePartHasConvexAndConcaveFaces) {
  const Problem problem = LoadPart("middle");
  const Solid& solid = *problem.solid;
  bool convex = false, concave = false;
  for (int m = 0; m < solid.num_faces(); ++m) {
    const CurvatureRange& k = solid.FaceCurvatureRange(m);
    if (k.k_max > 1e-6) convex = true;
    if (k.k_min < -1e-6) concave = true;
  }
  EXPECT_TRUE(convex);
  EXPECT_TRUE(concave);
}

// The projection is exact: on the surface, and the offset is along the normal.
TEST(Projection, NearestPointIsOnSurfaceAndNormal) {
  std::mt19937 rng(3);
  for (const std::string& part : kDefaultParts) {
    const Problem problem = LoadPart(part);
    const Solid& solid = *problem.solid;
    const BoundingBox& box = solid.bounding_box();
    std::uniform_real_distribution<double> u(-0.2, 1.2);
    for (int m = 0; m < solid.num_faces(); ++m) {
      const Face& f = solid.face(m);
      for (int trial = 0; trial < 50; ++trial) {
        const Vec3 p =
            box.min +
            Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.max - box.min);
        Vec3 q;
        ASSERT_TRUE(f.NearestSurfacePoint(p, &q));
        EXPECT_NEAR(f.Value(q) / f.Gradient(q).norm(), 0.0, 1e-12)
            << part << f.name();
        const Vec3 d = p - q;
        if (d.norm() > 1e-9) {
          const Vec3 n = f.Gradient(q).normalized();
          EXPECT_NEAR(std::abs(d.normalized().dot(n)), 1.0, 1e-9);
        }
      }
    }
  }
}

// The secular equation's root to full precision at every distance, from
// round-off off the surface to far away, against the closed forms of a
// cylinder and an off-centre sphere.
TEST(Projection, NearestPointMatchesClosedFormsAtEveryDistance) {
  const double r = 0.7;
  const Vec3 centre(0.3, -0.2, 0.5);
  QuadricCoefficients cyl;
  cyl.A.diagonal() << 1.0, 1.0, 0.0;
  cyl.c = -r * r;
  QuadricCoefficients sph;
  sph.A = Mat3::Identity();
  sph.b = -2.0 * centre;
  sph.c = centre.squaredNorm() - r * r;
  const QuadricFace cylinder("cylinder", cyl, "cylinder");
  const QuadricFace sphere("sphere", sph, "sphere");
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * M_PI);
  for (int k = 1; k <= 15; ++k) {
    for (const double side : {-1.0, 1.0}) {
      const double t = angle(rng), s = angle(rng);
      const double rho = r * (1.0 + side * std::pow(10.0, -k));
      const Vec3 dir(std::cos(t) * std::sin(s), std::sin(t) * std::sin(s),
                     std::cos(s));
      Vec3 q;
      const Vec3 p_cyl(rho * std::cos(t), rho * std::sin(t), 2.0 * s);
      ASSERT_TRUE(cylinder.NearestSurfacePoint(p_cyl, &q));
      const Vec3 on_cyl(r * std::cos(t), r * std::sin(t), 2.0 * s);
      EXPECT_LE((q - on_cyl).norm(), 4e-16 * r) << "cylinder, 1e-" << k;
      ASSERT_TRUE(sphere.NearestSurfacePoint(centre + rho * dir, &q));
      EXPECT_LE((q - (centre + r * dir)).norm(), 4e-16 * (r + centre.norm()))
          << "sphere, 1e-" << k;
    }
  }
}

TEST(Projection, CylinderAxisIsTheHardCase) {
  const Problem problem = LoadPart("root");
  const double r = problem.solid->parameters()["radius"];
  Vec3 q;
  ASSERT_TRUE(problem.solid->face(0).NearestSurfacePoint(Vec3(0, 0, 1), &q));
  EXPECT_NEAR(std::hypot(q.x(), q.y()), r, 1e-15);
  EXPECT_NEAR(problem.solid->Penetration(Vec3(0, 0, 1.5)), r, 1e-15);
}

// Distances against closed forms on the cylinder.
TEST(Distance, CylinderClosedForms) {
  const Problem problem = LoadPart("root");
  const Solid& s = *problem.solid;
  const double r = s.parameters()["radius"];
  // Inside, nearer the side than the caps.
  EXPECT_NEAR(s.Penetration(Vec3(0.3, 0.4, 1.5)), r - 0.5, 1e-12);
  EXPECT_NEAR(s.BoundaryDistance(Vec3(0.3, 0.4, 1.5)), r - 0.5, 1e-12);
  // Inside, nearer the bottom cap.
  EXPECT_NEAR(s.Penetration(Vec3(0.1, 0.0, 0.05)), 0.05, 1e-12);
  // Outside beside the side.
  EXPECT_EQ(s.Penetration(Vec3(2.0, 0.0, 1.0)), 0.0);
  EXPECT_NEAR(s.BoundaryDistance(Vec3(2.0, 0.0, 1.0)), 2.0 - r, 1e-12);
  // Outside beyond the rim: the nearest point is on the edge circle.
  const Vec3 p(1.5, 0.0, 3.4);
  EXPECT_NEAR(s.BoundaryDistance(p), std::hypot(1.5 - r, 0.4), 1e-12);
  // Above the top cap, inside the radius.
  EXPECT_NEAR(s.BoundaryDistance(Vec3(0.2, 0.1, 3.25)), 0.25, 1e-12);
}

TEST(Distance, MiddlePartEdgeAndConcaveFace) {
  const Problem problem = LoadPart("middle");
  const Solid& s = *problem.solid;
  const nlohmann::json& j = s.parameters();
  const double half = 0.5 * j["chord"].get<double>();
  // Beyond the trailing edge at mid-height of the edge plane: distance to it.
  const double drop = j["pressure_drop"];
  EXPECT_NEAR(s.BoundaryDistance(Vec3(half + 0.1, -0.5 * drop, 1.0)), 0.1,
              1e-12);
  // Beyond the trailing edge, above the suction corner (half, 0): the corner.
  const Vec3 p(half + 0.1, 0.2, 1.0);
  const double to_corner = std::hypot(0.1, 0.2);
  EXPECT_LE(s.BoundaryDistance(p), to_corner + 1e-12);
  // Under the concave face at mid-chord: straight down from it.
  const double sag = j["pressure_sag"];
  const double y_mid = -drop + sag;
  EXPECT_NEAR(s.BoundaryDistance(Vec3(0.0, y_mid - 0.01, 1.0)), 0.01, 1e-12);
  EXPECT_TRUE(s.Inside(Vec3(0.0, y_mid + 0.01, 1.0)));
  EXPECT_NEAR(s.Penetration(Vec3(0.0, y_mid + 0.01, 1.0)), 0.01, 1e-12);
}

TEST(Distance, QuadricsBoxIsConservative) {
  const Problem cyl = LoadPart("root");
  nlohmann::json as_quadrics = cyl.solid->AsQuadricsJson();
  const std::shared_ptr<const Solid> solid = MakeSolid(as_quadrics);
  const BoundingBox& exact = cyl.solid->bounding_box();
  const BoundingBox& sampled = solid->bounding_box();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(sampled.min[i], exact.min[i]);
    EXPECT_GE(sampled.max[i], exact.max[i]);
    EXPECT_LT(exact.min[i] - sampled.min[i], 0.1 * exact.Diagonal());
  }
  // Same faces, same distances.
  const Vec3 p(1.5, 0.2, 3.4);
  EXPECT_NEAR(solid->BoundaryDistance(p), cyl.solid->BoundaryDistance(p),
              1e-12);
}

// The distance enumeration before pruning (every face, edge and vertex, with
// dynamic-size Eigen): the brute-force reference for BoundaryDistance.
namespace reference {

bool OnSolid(const Solid& s, const Vec3& x, int except) {
  const double tol = 1e-10 * (1.0 + s.bounding_box().Diagonal());
  for (int k = 0; k < s.num_faces(); ++k) {
    if (k != except && SignedDistanceEstimate(s.face(k), x) < -tol) {
      return false;
    }
  }
  return true;
}

bool ProjectOnIntersection(const Solid& solid, const std::vector<int>& active,
                           const Vec3& p, Vec3* x_inout) {
  const int m = static_cast<int>(active.size());
  Vec3 x = *x_inout;
  for (int round = 0; round < 20; ++round) {
    for (int k : active) {
      const Face& f = solid.face(k);
      const Vec3 g = f.Gradient(x);
      const double gg = g.squaredNorm();
      if (gg > 0) x -= f.Value(x) / gg * g;
    }
  }
  Eigen::VectorXd nu = Eigen::VectorXd::Zero(m);
  const int n = 3 + m;
  for (int it = 0; it < 60; ++it) {
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd rhs(n);
    Mat3 h = 2.0 * Mat3::Identity();
    Vec3 r = 2.0 * (x - p);
    for (int a = 0; a < m; ++a) {
      const Face& f = solid.face(active[a]);
      const Vec3 g = f.Gradient(x);
      h += nu[a] * f.Hessian(x);
      r += nu[a] * g;
      kkt.block<3, 1>(0, 3 + a) = g;
      kkt.block<1, 3>(3 + a, 0) = g.transpose();
      rhs[3 + a] = f.Value(x);
    }
    kkt.topLeftCorner<3, 3>() = h;
    rhs.head<3>() = r;
    const Eigen::VectorXd step = kkt.fullPivLu().solve(rhs);
    if (!step.allFinite()) return false;
    x -= step.head<3>();
    nu -= step.tail(m);
    if (step.head<3>().norm() <= 1e-15 * (1.0 + x.norm())) break;
  }
  for (int k : active) {
    if (std::abs(SignedDistanceEstimate(solid.face(k), x)) >
        1e-11 * (1.0 + x.norm())) {
      return false;
    }
  }
  *x_inout = x;
  return true;
}

double OutsideDistance(const Solid& s, const Vec3& p) {
  const int n = s.num_faces();
  double lower = 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (int m = 0; m < n; ++m) {
    if (s.face(m).Value(p) >= 0.0) continue;
    Vec3 q;
    if (!s.face(m).NearestSurfacePoint(p, &q)) continue;
    const double d = (q - p).norm();
    lower = std::max(lower, d);
    if (OnSolid(s, q, m)) best = std::min(best, d);
  }
  if (best <= lower) return best;
  std::vector<std::vector<Vec3>> face_points(n);
  for (int m = 0; m < n; ++m) {
    face_points[m] = s.face(m).SurfaceStationaryPoints(p);
    for (const Vec3& q : face_points[m]) {
      if (OnSolid(s, q, m)) best = std::min(best, (q - p).norm());
    }
  }
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      std::vector<Vec3> seeds = face_points[a];
      seeds.insert(seeds.end(), face_points[b].begin(), face_points[b].end());
      seeds.push_back(p);
      for (const Vec3& seed : seeds) {
        Vec3 x = seed;
        if (ProjectOnIntersection(s, {a, b}, p, &x) && OnSolid(s, x, -1)) {
          best = std::min(best, (x - p).norm());
        }
        for (int c = b + 1; c < n; ++c) {
          Vec3 v = seed;
          if (ProjectOnIntersection(s, {a, b, c}, p, &v) && OnSolid(s, v, -1)) {
            best = std::min(best, (v - p).norm());
          }
        }
      }
    }
  }
  return best;
}

}  // namespace reference

// The pruned enumeration against the full one, on points spread around each
// part and on points on or near its faces and edges (where the nearest point
// is an edge or vertex and pruning is tightest).
TEST(Distance, PrunedEnumerationMatchesFullEnumeration) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const char* file :
       {"problems/middle.json", "problems/extra/middle-flatback.json",
        "problems/root.json", "problems/tip.json"}) {
    const Problem problem = LoadProblem(testing::SourcePath(file));
    const Solid& s = *problem.solid;
    const BoundingBox& box = s.bounding_box();
    const Vec3 pad = 0.3 * (box.max - box.min);
    auto random_point = [&] {
      const Vec3 t(u(rng), u(rng), u(rng));
      return Vec3(box.min - pad + t.cwiseProduct(box.max - box.min + 2 * pad));
    };
    int outside = 0, identical = 0;
    for (int trial = 0; trial < 600; ++trial) {
      Vec3 p = random_point();
      const int kind = trial % 3;  // spread, near a face, near an edge
      if (kind > 0) {
        const int a = trial / 3 % s.num_faces();
        Vec3 q;
        if (!s.face(a).NearestSurfacePoint(p, &q)) continue;
        const int b = (a + 1 + trial / 7 % (s.num_faces() - 1)) % s.num_faces();
        if (kind == 2 && !reference::ProjectOnIntersection(s, {a, b}, p, &q)) {
          continue;
        }
        // Exactly there, or off by 1e-12 .. 1e-2 in a random direction.
        const double offset =
            trial % 4 == 0 ? 0.0 : std::pow(10.0, -2.0 - 10.0 * u(rng));
        p = q + offset * Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
      }
      if (s.Inside(p)) continue;
      ++outside;
      const double expected = reference::OutsideDistance(s, p);
      const double d = s.BoundaryDistance(p);
      EXPECT_NEAR(d, expected, 1e-12 * expected)
          << file << " p = " << p.transpose();
      if (d == expected) ++identical;
    }
    EXPECT_GT(outside, 200) << file;
    std::printf("%s: %d of %d outside points bit-identical\n", file, identical,
                outside);
  }
}

TEST(Metrics, HandComputedPath) {
  const Problem problem = LoadPart("root");
  const double r = problem.solid->parameters()["radius"];
  Path path(3, 3);
  path << r, 0, 1,     // on the side
      0, 0, 1,         // on the axis: depth r
      -r - 0.2, 0, 1;  // outside by 0.2
  const Metrics m = ComputeMetrics(*problem.solid, path);
  EXPECT_DOUBLE_EQ(m.energy, r * r + (r + 0.2) * (r + 0.2));
  EXPECT_DOUBLE_EQ(m.length, r + r + 0.2);
  EXPECT_NEAR(m.max_penetration, r, 1e-15);
  EXPECT_NEAR(m.max_surface_gap, r, 1e-15);
}

TEST(Metrics, CylinderOptimalEnergyLimits) {
  // N = 2 is the straight chord.
  EXPECT_NEAR(CylinderOptimalEnergy(1.0, M_PI, 0.0, 2), 4.0, 1e-15);
  // Many waypoints: E ~ L^2 / n with L the helix length.
  const int n = 100001;
  const double helix = std::hypot(2.0, 1.0);
  EXPECT_NEAR(CylinderOptimalEnergy(1.0, 2.0, 1.0, n) * (n - 1), helix * helix,
              1e-6);
}

TEST(StraightLine, EvenlySpacedWithExactEnds) {
  const Problem problem = LoadPart("tip");
  const Path path = StraightLinePath(problem);
  ASSERT_EQ(path.rows(), problem.num_waypoints);
  EXPECT_EQ(Vec3(path.row(0).transpose()), problem.start);
  EXPECT_EQ(Vec3(path.row(path.rows() - 1).transpose()), problem.goal);
  const double step =
      (problem.goal - problem.start).norm() / (problem.num_waypoints - 1);
  for (int i = 0; i + 1 < path.rows(); ++i) {
    EXPECT_NEAR((path.row(i + 1) - path.row(i)).norm(), step, 1e-12);
  }
}

}  // namespace
}  // namespace bladepath
