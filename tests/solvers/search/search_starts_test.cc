// The shared starts (solvers/search/starts.h) on the default parts: every
// kind has N rows from the start to the goal, the projected start lies on the
// boundary where it had to move, the push-outs differ from each other and
// leave the solid, and EvenlySpaced gives equal segments along one face.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "problems/metrics.h"
#include "problems/problem.h"
#include "solvers/search/resample.h"
#include "solvers/search/starts.h"
#include "tests/test_util.h"

namespace bladepath::search {
namespace {

using testing::LoadPart;

const char* const kParts[] = {"root", "middle", "tip"};
const char* const kModes[] = {"outside", "on_surface"};
// The Ceres backend's default count of sideways push-out directions.
constexpr int kDirections = 8;
// |distance to the boundary| below this counts as on it (metres).
constexpr double kOnBoundary = 1e-9;

// f(problem) for every default part in both feasibility modes, traced.
template <class F>
void ForEachPartAndMode(F f) {
  for (const char* part : kParts) {
    for (const char* mode : kModes) {
      SCOPED_TRACE(std::string(part) + " " + mode);
      f(LoadPart(part, mode));
    }
  }
}

// N rows, row 0 the start and row N-1 the goal exactly, every entry finite.
void ExpectStartToGoal(const Problem& p, const Path& path,
                       const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(path.rows(), p.num_waypoints);
  ASSERT_EQ(path.cols(), 3);
  EXPECT_EQ(Vec3(path.row(0).transpose()), p.start);
  EXPECT_EQ(Vec3(path.row(path.rows() - 1).transpose()), p.goal);
  EXPECT_TRUE(path.allFinite());
}

// Pairwise apart by more than a millionth of the part's size.
void ExpectDistinct(const Problem& p, const std::vector<Path>& paths) {
  for (size_t a = 0; a < paths.size(); ++a) {
    for (size_t b = a + 1; b < paths.size(); ++b) {
      EXPECT_GT(LargestWaypointDistance(paths[a], paths[b]), 1e-6 * p.Size())
          << a << " vs " << b;
    }
  }
}

TEST(SearchStarts, StraightRunsFromStartToGoal) {
  for (const char* part : kParts) {
    const Problem p = LoadPart(part, "outside");
    ExpectStartToGoal(p, StraightLinePath(p), part);
    // The same line as StraightLineAt at the problem's own N.
    EXPECT_TRUE(StraightLineAt(p, p.num_waypoints) == StraightLinePath(p));
  }
}

// Outside: each waypoint of the straight line inside the solid is moved onto
// the boundary, the others stay exactly where they were. On the surface:
// every interior waypoint is on the boundary.
TEST(SearchStarts, ProjectedStartLiesOnTheBoundaryWhereItMoved) {
  ForEachPartAndMode([](const Problem& p) {
    const Solid& solid = *p.solid;
    const Path straight = StraightLinePath(p);
    const Path projected = ProjectedStart(p, p.num_waypoints);
    ExpectStartToGoal(p, projected, "projected");
    const bool on_surface = p.feasibility == Feasibility::kOnSurface;
    int moved = 0;
    for (int i = 1; i + 1 < p.num_waypoints; ++i) {
      const Vec3 s = straight.row(i).transpose();
      const Vec3 q = projected.row(i).transpose();
      if (on_surface || solid.Inside(s)) {
        ++moved;
        EXPECT_LT(std::abs(solid.BoundaryDistance(q)), kOnBoundary) << i;
      } else {
        EXPECT_EQ(q, s) << i;
      }
    }
    // The chord of every default part passes through the solid, so the
    // assertions above are not about an empty set.
    EXPECT_GT(moved, 0);
  });
}

// The straight line, its nearest boundary points, then one path per
// direction (every ray leaves a bounded part, so none is left out), each of
// the last with no waypoint inside the solid.
TEST(SearchStarts, PushOutsAreDistinctAndLeaveTheSolid) {
  for (const char* part : kParts) {
    SCOPED_TRACE(part);
    const Problem p = LoadPart(part, "outside");
    const std::vector<Path> paths =
        PushOutPaths(p, p.num_waypoints, kDirections);
    ASSERT_EQ(paths.size(), 2u + kDirections);
    for (size_t k = 0; k < paths.size(); ++k) {
      ExpectStartToGoal(p, paths[k], "push-out " + std::to_string(k));
    }
    EXPECT_TRUE(paths[0] == StraightLinePath(p));
    for (size_t k = 1; k < paths.size(); ++k) {
      for (int i = 1; i + 1 < p.num_waypoints; ++i) {
        EXPECT_FALSE(p.solid->Inside(paths[k].row(i).transpose()))
            << "push-out " << k << " waypoint " << i;
      }
    }
    ExpectDistinct(p, paths);
  }
}

// Four detours, apart from each other. On the surface every interior
// waypoint is put on the nearest point of its nearest face's surface
// (|F / |grad F|| of some face below 1e-9 m). That point need not bound the
// solid: on the middle part some lie on a face's continuation beyond the
// part, so the boundary distance is not what is asserted here.
TEST(SearchStarts, DetoursGoRoundOnFourDistinctSides) {
  ForEachPartAndMode([](const Problem& p) {
    const Solid& solid = *p.solid;
    const std::vector<Path> detours = DetourPaths(p, p.num_waypoints);
    ASSERT_EQ(detours.size(), 4u);
    for (size_t k = 0; k < detours.size(); ++k) {
      ExpectStartToGoal(p, detours[k], "detour " + std::to_string(k));
      if (p.feasibility != Feasibility::kOnSurface) continue;
      for (int i = 1; i + 1 < p.num_waypoints; ++i) {
        const Vec3 q = detours[k].row(i).transpose();
        double nearest = std::numeric_limits<double>::infinity();
        for (int m = 0; m < solid.num_faces(); ++m) {
          nearest = std::min(
              nearest, std::abs(SignedDistanceEstimate(solid.face(m), q)));
        }
        EXPECT_LT(nearest, kOnBoundary) << "detour " << k << " waypoint " << i;
      }
    }
    ExpectDistinct(p, detours);
  });
}

TEST(SearchStarts, EvenlySpacedProjectedStartRunsFromStartToGoal) {
  ForEachPartAndMode([](const Problem& p) {
    ExpectStartToGoal(p, EvenlySpaced(p, ProjectedStart(p, p.num_waypoints)),
                      "spaced");
  });
}

// On one face, a plane, where the projection moves nothing: the bottom cap
// z = z_min. A bunched polyline across it (between the straight line's
// first and last inside waypoints, dropped onto the cap: inside the cross-
// section, which is convex or, for the cone, widest there) comes out with
// the same ends, on the cap, and with segments equal to 1e-9 relative.
TEST(SearchStarts, EvenlySpacedGivesEqualSegmentsOnOneFace) {
  ForEachPartAndMode([](const Problem& p) {
    const Solid& solid = *p.solid;
    const double z_min = solid.parameters().at("z_min").get<double>();
    const Path straight = StraightLinePath(p);
    int first = -1, last = -1;
    for (int i = 0; i < p.num_waypoints; ++i) {
      if (!solid.Inside(straight.row(i).transpose())) continue;
      if (first < 0) first = i;
      last = i;
    }
    ASSERT_LT(first, last);
    Vec3 a = straight.row(first).transpose();
    Vec3 b = straight.row(last).transpose();
    a.z() = z_min;
    b.z() = z_min;
    const int n = p.num_waypoints;
    Path bunched(n, 3);
    for (int i = 0; i < n; ++i) {
      const double t = std::pow(static_cast<double>(i) / (n - 1), 3);
      bunched.row(i) = (a + t * (b - a)).transpose();
    }
    bunched.row(n - 1) = b.transpose();
    const Path spaced = EvenlySpaced(p, bunched);
    ASSERT_EQ(spaced.rows(), n);
    EXPECT_TRUE(spaced.row(0) == bunched.row(0));
    EXPECT_TRUE(spaced.row(n - 1) == bunched.row(n - 1));
    EXPECT_TRUE(spaced.allFinite());
    const double segment = (b - a).norm() / (n - 1);
    for (int i = 0; i < n; ++i) {
      const Vec3 q = spaced.row(i).transpose();
      EXPECT_LT(std::abs(q.z() - z_min), kOnBoundary) << i;
      EXPECT_LT(solid.BoundaryDistance(q), kOnBoundary) << i;
      if (i == 0) continue;
      const double length = (spaced.row(i) - spaced.row(i - 1)).norm();
      EXPECT_NEAR(length / segment, 1.0, 1e-9) << i;
    }
    // The input was not already evenly spaced.
    EXPECT_GT(LargestWaypointDistance(spaced, bunched), 0.1 * segment);
  });
}

}  // namespace
}  // namespace bladepath::search
