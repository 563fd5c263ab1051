// The robot metrics on several threads: the same bits as on one, because a
// chord's refinement can be replayed at any larger stop (ChordStops).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "problems/blade/blade_loft.h"
#include "problems/parallel.h"
#include "problems/problem.h"
#include "problems/robot_depth.h"
#include "problems/robot_metrics.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// The span [0.45, 0.6] of IEA-15 round its trailing edge.
const Problem& TrailingEdge() {
  static const Problem problem = LoadProblem(
      testing::SourcePath("problems/robot/iea15-round-trailing-edge.json"));
  return problem;
}

const BladeLoftFace& Loft() {
  return dynamic_cast<const BladeLoftFace&>(TrailingEdge().solid->face(0));
}

// Footprints on the suction side from phi0 to phi1 (section s0 to s1):
// shallow chords, whose bounds stop at the largest so far.
Path AlongTheSurface(double phi0, double phi1, double s0, double s1, int n) {
  Path p(n, 3);
  for (int i = 0; i < n; ++i) {
    const double u = static_cast<double>(i) / (n - 1);
    p.row(i) = Loft()
                   .SurfacePoint(phi0 + u * (phi1 - phi0), s0 + u * (s1 - s0))
                   .transpose();
  }
  return p;
}

void ExpectSameBits(const RobotMetrics& a, const RobotMetrics& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.max_step, b.max_step);
  EXPECT_EQ(a.min_step, b.min_step);
  EXPECT_EQ(a.min_foot_margin, b.min_foot_margin);
  EXPECT_EQ(a.start_foot_margin, b.start_foot_margin);
  EXPECT_EQ(a.goal_foot_margin, b.goal_foot_margin);
  EXPECT_EQ(a.max_segment_depth, b.max_segment_depth);
}

// At every recorded stop, between two, below the first and above all, the
// replay gives what a refinement with that stop_below returns.
TEST(ChordStops, ReplayMatchesARefinementAtEveryLargerStop) {
  const Solid& solid = *TrailingEdge().solid;
  const std::pair<Vec3, Vec3> chords[] = {
      {Loft().SurfacePoint(1.0, 0.5), Loft().SurfacePoint(1.1, 0.5)},
      {Loft().SurfacePoint(0.03, 0.55),
       Loft().SurfacePoint(2.0 * M_PI - 0.03, 0.551)}};
  for (const auto& [a, b] : chords) {
    for (const double ran_with : {0.0, 5e-5}) {
      ChordStops stops;
      const ChordDepth full = BoundedChordDepth(
          solid, a, b, ran_with, kBoundedChordDepthMaxSamples, &stops);
      ASSERT_GT(stops.stops.size(), 10u);
      EXPECT_EQ(stops.final_depth, full.depth);
      std::vector<double> probes = {ran_with, 1.0};
      for (size_t k = 0; k < stops.stops.size(); k += 37) {
        const double top = stops.stops[k].first;
        probes.push_back(top);
        probes.push_back(std::nextafter(top, 0.0));
        probes.push_back(0.5 * (top + ran_with));
      }
      for (const double stop : probes) {
        if (stop < ran_with) continue;
        double replayed = -1.0;
        ASSERT_TRUE(stops.DepthAt(stop, &replayed));
        EXPECT_EQ(replayed, BoundedChordDepth(solid, a, b, stop).depth)
            << "stop_below " << stop;
      }
      double unused = 0.0;
      if (ran_with > 0.0) {
        EXPECT_FALSE(stops.DepthAt(0.5 * ran_with, &unused));
      }
    }
  }
}

// One worker against three (every third footprint and chord each: uneven
// shares), on a loft (shallow chords along the suction side and deep ones
// across the trailing edge) and on the paper's middle part, one against two.
TEST(RobotMetricsThreads, WorkerCountsGiveTheSameBits) {
  const Robot& robot = *TrailingEdge().robot;
  const Path along = AlongTheSurface(0.6, 1.6, 0.47, 0.58, 17);
  Path across = AlongTheSurface(0.2, 0.02, 0.52, 0.53, 9);
  across.conservativeResize(18, 3);
  across.bottomRows(9) =
      AlongTheSurface(2.0 * M_PI - 0.02, 2.0 * M_PI - 0.2, 0.53, 0.54, 9);
  for (const Path* path : {&along, static_cast<const Path*>(&across)}) {
    const RobotMetrics one =
        ComputeRobotMetrics(*TrailingEdge().solid, robot, *path, 1);
    EXPECT_GT(one.max_segment_depth, 0.0);
    ExpectSameBits(one,
                   ComputeRobotMetrics(*TrailingEdge().solid, robot, *path, 3));
  }
  const Problem middle =
      LoadProblem(testing::SourcePath("problems/robot/middle.json"));
  const Path straight = StraightLinePath(middle);
  const RobotMetrics one =
      ComputeRobotMetrics(*middle.solid, *middle.robot, straight, 1);
  EXPECT_GT(one.max_segment_depth, 0.01);
  ExpectSameBits(
      one, ComputeRobotMetrics(*middle.solid, *middle.robot, straight, 2));
}

TEST(RunWorkers, EveryWorkerRunsOnceAndAnErrorReachesTheCaller) {
  std::vector<int> runs(4, 0);
  RunWorkers(4, [&](int w, int n) {
    EXPECT_EQ(n, 4);
    ++runs[w];
  });
  EXPECT_EQ(runs, std::vector<int>(4, 1));
  EXPECT_THROW(RunWorkers(3,
                          [](int w, int) {
                            if (w == 2) throw std::runtime_error("worker 2");
                          }),
               std::runtime_error);
  EXPECT_GE(WorkerThreads(), 1);
}

}  // namespace
}  // namespace bladepath
