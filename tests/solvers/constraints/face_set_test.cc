// The face constraint as a constraint set: its bounds and metric per row
// kind and mode, its rows' values and derivatives against the face's own,
// the rows of a face assignment and their reassignment (Ceres), and
// PathNlp's assembly of them.
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>
#include <vector>

#include "problems/problem.h"
#include "solvers/constraints/face.h"
#include "solvers/ipopt/path_nlp.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

using constraints::FaceRow;
using constraints::FaceSet;
using testing::LoadPart;

// Rows of every kind on the middle part (curved faces, full quadric A).
std::vector<FaceRow> MixedRows(const Problem& p, int n) {
  std::vector<FaceRow> rows;
  for (int i = 1; i <= n - 2; ++i) {
    for (int k = 0; k < p.solid->num_faces(); k += 1 + (i % 2)) {
      rows.push_back({i, k, static_cast<FaceRow::Kind>(k % 3)});
    }
  }
  return rows;
}

TEST(FaceSet, BoundsAndMetricFollowTheRowKindAndMode) {
  const Problem p = LoadPart("middle", "outside");
  const FaceSet outside(*p.solid, Feasibility::kOutside,
                        {{1, 0, FaceRow::Kind::kAtMost},
                         {2, 0, FaceRow::Kind::kEqual},
                         {3, 1, FaceRow::Kind::kAtLeast}});
  EXPECT_EQ(outside.metric(), "max_penetration");
  EXPECT_EQ(outside.span(), 1);
  EXPECT_EQ(outside.num_rows(), 3);
  EXPECT_EQ(outside.lower(0), -constraints::kInfinity);
  EXPECT_EQ(outside.upper(0), 0.0);
  EXPECT_EQ(outside.lower(1), 0.0);
  EXPECT_EQ(outside.upper(1), 0.0);
  EXPECT_EQ(outside.lower(2), 0.0);
  EXPECT_EQ(outside.upper(2), constraints::kInfinity);
  EXPECT_EQ(outside.first_waypoint(2), 3);
  const FaceSet on_surface(*p.solid, Feasibility::kOnSurface,
                           std::vector<FaceRow>{});
  EXPECT_EQ(on_surface.metric(), "max_surface_gap");
  EXPECT_THROW(FaceSet(*p.solid, Feasibility::kOutside,
                       {{1, p.solid->num_faces(), FaceRow::Kind::kAtMost}}),
               std::invalid_argument);
  EXPECT_THROW(
      FaceSet(*p.solid, Feasibility::kOutside, {{0, 0, FaceRow::Kind::kEqual}}),
      std::invalid_argument);
}

// Each row is its face, bit for bit: the NLP's values and derivatives do
// not depend on whether the face is read directly or through the set.
TEST(FaceSet, RowsAreTheFacesValuesAndDerivatives) {
  const Problem p = LoadPart("middle", "outside");
  const int n = 7;
  const std::vector<FaceRow> rows = MixedRows(p, n);
  const FaceSet set(*p.solid, Feasibility::kOutside, rows);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int r = 0; r < set.num_rows(); ++r) {
    const Vec3 q(u(rng), u(rng), u(rng));
    const Face& face = p.solid->face(rows[r].face);
    const constraints::RowEval e = set.Evaluate(r, &q, true);
    EXPECT_EQ(e.value, face.Value(q));
    const Vec3 g = e.gradient.head<3>();
    const Mat3 h = e.hessian.topLeftCorner<3, 3>();
    EXPECT_EQ(g, face.Gradient(q));
    EXPECT_EQ(h, face.Hessian(q));
    EXPECT_EQ(e.gradient.tail<3>().norm(), 0.0);
    EXPECT_EQ(set.Evaluate(r, &q, false).value, face.Value(q));
  }
}

// A random assignment of n waypoints on `solid`'s faces, held at random.
search::FaceAssignment RandomAssignment(const Solid& solid, int n,
                                        std::mt19937* rng) {
  std::uniform_int_distribution<int> face(0, solid.num_faces() - 1);
  search::FaceAssignment a(n);
  for (search::WaypointFace& w : a) w = {face(*rng), (*rng)() % 2 == 1};
  return a;
}

// An assignment's rows: outside, one per free waypoint on its face, kEqual
// if held, else kAtMost; on_surface, every face at every free waypoint,
// kEqual on the assigned one and kAtLeast on the others.
TEST(FaceSet, AssignmentRowsHoldTheAssignedFaces) {
  const Problem p = LoadPart("middle", "outside");
  const int faces = p.solid->num_faces();
  ASSERT_GE(faces, 2);
  const search::FaceAssignment a = {
      {0, false}, {1, true}, {0, false}, {faces - 1, true}, {0, false}};
  const FaceSet outside(*p.solid, Feasibility::kOutside, a);
  ASSERT_EQ(outside.num_rows(), 3);
  for (int r = 0; r < 3; ++r) {
    EXPECT_EQ(outside.first_waypoint(r), r + 1);
    EXPECT_EQ(outside.lower(r), a[r + 1].held ? 0.0 : -constraints::kInfinity);
    EXPECT_EQ(outside.upper(r), 0.0);
  }
  const Vec3 q(0.1, -0.2, 0.3);
  EXPECT_EQ(outside.Evaluate(2, &q, false).value,
            p.solid->face(faces - 1).Value(q));
  const FaceSet on_surface(*p.solid, Feasibility::kOnSurface, a);
  ASSERT_EQ(on_surface.num_rows(), 3 * faces);
  for (int r = 0; r < on_surface.num_rows(); ++r) {
    const int i = 1 + r / faces, m = r % faces;
    EXPECT_EQ(on_surface.first_waypoint(r), i);
    EXPECT_EQ(on_surface.lower(r), 0.0);
    EXPECT_EQ(on_surface.upper(r),
              m == a[i].face ? 0.0 : constraints::kInfinity);
    EXPECT_EQ(on_surface.Evaluate(r, &q, false).value,
              p.solid->face(m).Value(q));
  }
}

// Assign makes the set that the constructor makes from the same
// assignment: every row's waypoint, bounds, value and derivatives, bit for
// bit, in both modes and over several reassignments of one set.
TEST(FaceSet, AssignGivesTheSetBuiltWithTheAssignment) {
  const Problem p = LoadPart("middle", "outside");
  const int n = 9;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (const Feasibility mode :
       {Feasibility::kOutside, Feasibility::kOnSurface}) {
    FaceSet updated(*p.solid, mode, RandomAssignment(*p.solid, n, &rng));
    for (int round = 0; round < 5; ++round) {
      const search::FaceAssignment a = RandomAssignment(*p.solid, n, &rng);
      updated.Assign(a);
      const FaceSet built(*p.solid, mode, a);
      ASSERT_EQ(updated.num_rows(), built.num_rows());
      for (int r = 0; r < built.num_rows(); ++r) {
        EXPECT_EQ(updated.first_waypoint(r), built.first_waypoint(r));
        EXPECT_EQ(updated.lower(r), built.lower(r));
        EXPECT_EQ(updated.upper(r), built.upper(r));
        const Vec3 q(u(rng), u(rng), u(rng));
        const constraints::RowEval x = updated.Evaluate(r, &q, true);
        const constraints::RowEval y = built.Evaluate(r, &q, true);
        EXPECT_EQ(x.value, y.value);
        EXPECT_EQ(x.gradient, y.gradient);
        EXPECT_EQ(x.hessian, y.hessian);
      }
    }
    EXPECT_THROW(updated.Assign(RandomAssignment(*p.solid, n + 1, &rng)),
                 std::invalid_argument);
    search::FaceAssignment bad = RandomAssignment(*p.solid, n, &rng);
    bad[2].face = p.solid->num_faces();
    EXPECT_THROW(updated.Assign(bad), std::invalid_argument);
  }
}

// PathNlp over the face set alone: row r's value is F at its waypoint, its
// Jacobian row the face gradient in that waypoint's 3 columns, and the
// Hessian's diagonal block the energy's 4 I plus lambda_r H_r.
TEST(FaceSet, PathNlpReadsItsRowsInOrder) {
  const Problem p = LoadPart("middle", "outside");
  const int n = 7;
  const std::vector<FaceRow> rows = MixedRows(p, n);
  const ipopt::PathNlp nlp(
      p.start, p.goal, n,
      {std::make_shared<FaceSet>(*p.solid, Feasibility::kOutside, rows)});
  ASSERT_EQ(nlp.num_constraints(), static_cast<int>(rows.size()));
  ASSERT_EQ(nlp.jacobian_nnz(), 3 * static_cast<int>(rows.size()));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::vector<double> x(nlp.num_variables());
  for (double& v : x) v = u(rng);
  const auto point = [&](int i) {
    return Vec3(x[3 * (i - 1)], x[3 * (i - 1) + 1], x[3 * (i - 1) + 2]);
  };
  std::vector<double> g(rows.size()), lo(rows.size()), hi(rows.size());
  nlp.Constraints(x.data(), g.data());
  nlp.ConstraintBounds(lo.data(), hi.data());
  std::vector<int> jr(nlp.jacobian_nnz()), jc(nlp.jacobian_nnz());
  std::vector<double> jv(nlp.jacobian_nnz());
  nlp.JacobianStructure(jr.data(), jc.data());
  nlp.JacobianValues(x.data(), jv.data());
  for (size_t r = 0; r < rows.size(); ++r) {
    const Face& face = p.solid->face(rows[r].face);
    const Vec3 q = point(rows[r].waypoint);
    EXPECT_EQ(g[r], face.Value(q));
    EXPECT_EQ(hi[r], rows[r].kind == FaceRow::Kind::kAtLeast
                         ? ipopt::PathNlp::kInfinity
                         : 0.0);
    for (int d = 0; d < 3; ++d) {
      EXPECT_EQ(jr[3 * r + d], static_cast<int>(r));
      EXPECT_EQ(jc[3 * r + d], 3 * (rows[r].waypoint - 1) + d);
      EXPECT_EQ(jv[3 * r + d], face.Gradient(q)[d]);
    }
  }
  std::vector<double> lambda(rows.size());
  for (double& v : lambda) v = 2 * u(rng);
  const double obj_factor = 0.7;
  std::vector<double> hv(nlp.hessian_nnz());
  nlp.HessianValues(x.data(), obj_factor, lambda.data(), hv.data());
  constexpr int kRow[6] = {0, 1, 1, 2, 2, 2};
  constexpr int kCol[6] = {0, 0, 1, 0, 1, 2};
  for (int i = 1; i <= n - 2; ++i) {
    Mat3 block = 4.0 * obj_factor * Mat3::Identity();
    for (size_t r = 0; r < rows.size(); ++r) {
      if (rows[r].waypoint != i) continue;
      block += lambda[r] * p.solid->face(rows[r].face).Hessian(point(i));
    }
    for (int t = 0; t < 6; ++t) {
      EXPECT_EQ(hv[9 * (i - 1) + t], block(kRow[t], kCol[t]));
    }
    if (i < n - 2) {
      for (int d = 0; d < 3; ++d) {
        EXPECT_EQ(hv[9 * (i - 1) + 6 + d], -2.0 * obj_factor);
      }
    }
  }
}

}  // namespace
}  // namespace bladepath
