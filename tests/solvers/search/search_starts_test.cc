// The shared starts (solvers/search/starts.h) on the default parts: every
// kind has N rows from the start to the goal, the projected start lies on the
// boundary where it had to move, and the push-outs differ from each other
// and leave the solid.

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

}  // namespace
}  // namespace bladepath::search
