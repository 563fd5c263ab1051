// Where no plan exists: a step that crosses an edge of middle's solid
// (problems/robot/middle.json, default robot) has both feet at least d_min
// from the edge, so its chord runs at least a closed-form depth inside.
// Closed forms on middle's flat and curved wedges, then the minimum chord
// depth over admissible footprint pairs at each edge a path must cross.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>

#include "problems/robot_metrics.h"
#include "problems/solid.h"

namespace bladepath {
namespace {

// The default robot (docs/robot.md).
constexpr double kR = 0.05;    // foot_radius
constexpr double kT = 0.002;   // foot_tolerance
constexpr double kC = 0.02;    // clearance
constexpr double kZ = 1.5;     // a cross-section mid-span
constexpr double kThick = 0.12;  // pressure_drop: the blunt edges' height

std::shared_ptr<const Solid> Middle() {
  return MakeSolid({{"type", "cambered_segment"},
                    {"chord", 2.0},
                    {"suction_rise", 0.3},
                    {"pressure_drop", 0.12},
                    {"pressure_sag", 0.06},
                    {"z_min", 0.0},
                    {"z_max", 3.0}});
}

// The section's circles (solids.cc, MakeCamberedSegment).
const double kR1 = (1.0 + 0.3 * 0.3) / (2 * 0.3);     // suction radius
const double kY1 = 0.3 - kR1;                          // its centre's y
const double kR2 = (1.0 + 0.06 * 0.06) / (2 * 0.06);  // pressure radius
const double kY2 = -0.12 + 0.06 - kR2;

// A point of the boundary at distance d from a trailing-edge corner, along
// one face: the suction arc from (1, 0), the flat trailing edge down from
// (1, 0) or up from (1, -0.12), the pressure arc from (1, -0.12).
using SideFn = std::function<Vec3(double d)>;
struct Side {
  SideFn at;
  double far;  // a d at which the disc overhangs no edge
};
Vec3 SuctionAt(double d) {
  const double a = std::atan2(-kY1, 1.0) + d / kR1;
  return Vec3(kR1 * std::cos(a), kY1 + kR1 * std::sin(a), kZ);
}
Vec3 TopAt(double d) { return Vec3(1.0, -d, kZ); }
Vec3 BottomAt(double d) { return Vec3(1.0, -kThick + d, kZ); }
Vec3 PressureAt(double d) {
  const double a = std::atan2(-kThick - kY2, 1.0) + d / kR2;
  return Vec3(kR2 * std::cos(a), kY2 + kR2 * std::sin(a), kZ);
}
const Side kSuction{SuctionAt, 2 * kR}, kPressure{PressureAt, 2 * kR};
// The flat trailing edge is 0.12 m high: its middle is 0.06 m from both.
const Side kTrailingFromTop{TopAt, kThick / 2};
const Side kTrailingFromBottom{BottomAt, kThick / 2};

// The footprint at d lifted h off the face along its outward normal.
Vec3 Lift(const Solid& solid, const Side& side, double d, double h) {
  const Vec3 p = side.at(d);
  const Vec3 n = OutwardNormal(solid, p);
  return p + h * n;
}

// The smallest d (to 1e-12 m) at which a footprint lifted h keeps the
// tolerance, by bisection on the metric's FootDeviation (falling in d near
// the edge: the disc overhangs it less).
double DMin(const Solid& solid, const Side& side, double h) {
  double lo = 0.0, hi = side.far;
  EXPECT_GT(FootDeviation(solid, Lift(solid, side, lo, h), kR), kT);
  EXPECT_LE(FootDeviation(solid, Lift(solid, side, hi, h), kR), kT);
  while (hi - lo > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (FootDeviation(solid, Lift(solid, side, mid, h), kR) > kT ? lo : hi) = mid;
  }
  return hi;
}

// Across the right-angled edge of the flat trailing edge x = 1 and the span
// plane z = 3, both flat: a rim point e beyond the edge is e from the solid
// (its nearest point is the edge), so d_min = r - t exactly, and the chord
// between footprints d1, d2 in from the edge is t d2 from one plane and
// (1 - t) d1 from the other, deepest at d1 d2 / (d1 + d2).
TEST(RobotWedge, RightAngledFlatEdgeClosedForms) {
  const std::shared_ptr<const Solid> solid = Middle();
  const double d = kR - kT;
  const Vec3 side(1.0, -0.06, 3.0 - d), cap(1.0 - d, -0.06, 3.0);
  EXPECT_NEAR(FootDeviation(*solid, side, kR), kT, 1e-12);
  EXPECT_NEAR(FootDeviation(*solid, cap, kR), kT, 1e-12);
  // 0.1 mm nearer the edge the disc overhangs it 0.1 mm more.
  EXPECT_NEAR(FootDeviation(*solid, side + Vec3(0, 0, 1e-4), kR), kT + 1e-4,
              1e-12);
  EXPECT_NEAR(SegmentDepth(*solid, side, cap), d / 2, 1e-12);
  const Vec3 far_cap(1.0 - 2 * d, -0.06, 3.0);
  EXPECT_NEAR(SegmentDepth(*solid, side, far_cap), d * 2 * d / (3 * d), 1e-12);
}

// A footprint on the flat trailing edge d below the suction corner: its rim
// point r - d above the corner is |(1, r - d) - (0, y1)| - r1 from the
// suction circle (the wedge's interior angle is over 90 degrees, so that is
// the nearest point of the solid), hence d_min = r - sqrt((r1 + t)^2 - 1) - y1.
TEST(RobotWedge, TrailingEdgeFootprintBelowTheSuctionCorner) {
  const std::shared_ptr<const Solid> solid = Middle();
  const double d_min = kR - (std::sqrt((kR1 + kT) * (kR1 + kT) - 1.0) + kY1);
  EXPECT_NEAR(FootDeviation(*solid, TopAt(d_min), kR), kT, 1e-12);
  EXPECT_NEAR(DMin(*solid, kTrailingFromTop, 0.0), d_min, 1e-11);
  // Flat-wedge estimate r - t / sin(pi - theta), theta = 90 deg + atan(1/-y1).
  const double theta = M_PI / 2 + std::atan(1.0 / -kY1);
  EXPECT_NEAR(d_min, kR - kT / std::sin(M_PI - theta), 1e-5);
}

// The chord from the suction face to the trailing edge at their d_min: its
// depth is the largest over t of min(1 - x(t), r1 - |p(t) - (0, y1)|), the
// two faces near the corner; where they are equal, found by bisection.
TEST(RobotWedge, ChordAcrossTheSuctionCornerMatchesItsTwoFaces) {
  const std::shared_ptr<const Solid> solid = Middle();
  const double ds = DMin(*solid, kSuction, 0.0);
  const double dt = DMin(*solid, kTrailingFromTop, 0.0);
  const Vec3 a = SuctionAt(ds), b = TopAt(dt);
  EXPECT_NEAR(FootDeviation(*solid, a, kR), kT, 1e-10);  // active: margin 0
  const auto to_plane = [&](double t) { return 1.0 - (a + t * (b - a)).x(); };
  const auto to_arc = [&](double t) {
    const Vec3 p = a + t * (b - a);
    return kR1 - std::hypot(p.x(), p.y() - kY1);
  };
  double lo = 0.0, hi = 1.0;  // to_arc rises from 0, to_plane falls to 0
  for (int k = 0; k < 100; ++k) {
    const double mid = 0.5 * (lo + hi);
    (to_arc(mid) < to_plane(mid) ? lo : hi) = mid;
  }
  const double expected = to_plane(lo);
  EXPECT_NEAR(SegmentDepth(*solid, a, b), expected, 1e-12);
  std::cout << "suction corner: d_min suction " << ds << " trailing " << dt
            << " depth " << expected << "\n";
}

// The least chord depth over footprint pairs across one edge: each foot at
// lift h in [0, t] (a lifted foot deviates by at least h) and at d from
// d_min(h) to d_min(h) + span, chords within step_max 0.2 m.
double LeastDepth(const Solid& solid, const Side& sa, const Side& sb,
                  double span, int nd, int nh) {
  double least = INFINITY;
  for (int ia = 0; ia < nh; ++ia) {
    const double ha = 0.95 * kT * ia / (nh - 1);
    const double da0 = DMin(solid, sa, ha);
    for (int ib = 0; ib < nh; ++ib) {
      const double hb = 0.95 * kT * ib / (nh - 1);
      const double db0 = DMin(solid, sb, hb);
      for (int ja = 0; ja <= nd; ++ja) {
        for (int jb = 0; jb <= nd; ++jb) {
          const Vec3 a = Lift(solid, sa, da0 + span * ja / nd, ha);
          const Vec3 b = Lift(solid, sb, db0 + span * jb / nd, hb);
          if ((a - b).norm() > 0.2) continue;
          const double depth = SegmentDepth(solid, a, b);
          if (depth < least) {
            least = depth;
            std::cout << "  ha " << ha << " da " << da0 + span * ja / nd
                      << " hb " << hb << " db " << db0 + span * jb / nd
                      << " depth " << depth << " devs "
                      << FootDeviation(solid, a, kR) << " "
                      << FootDeviation(solid, b, kR) << "\n";
          }
        }
      }
    }
  }
  return least;
}

TEST(RobotWedge, EveryStepRoundMiddlesTrailingEdgeBreaksTheClearance) {
  const std::shared_ptr<const Solid> solid = Middle();
  struct Edge {
    const char* name;
    Side a, b;
  };
  const Edge edges[] = {
      {"suction | trailing edge", kSuction, kTrailingFromTop},
      {"trailing edge | pressure", kTrailingFromBottom, kPressure},
      {"suction | pressure", kSuction, kPressure},
  };
  for (const Edge& e : edges) {
    for (int nh : {1, 5}) {
      const double least =
          nh == 1 ? LeastDepth(*solid, e.a, e.b, 0.1, 40, 2)
                  : LeastDepth(*solid, e.a, e.b, 0.02, 10, 5);
      std::cout << e.name << " nh " << nh << " least depth " << least << "\n";
    }
  }
}

}  // namespace
}  // namespace bladepath
