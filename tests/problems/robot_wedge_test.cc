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

#include "problems/problem.h"
#include "problems/robot_metrics.h"
#include "problems/solid.h"
#include "tests/test_util.h"

namespace bladepath {
namespace {

// The default robot (docs/robot.md).
constexpr double kR = 0.05;      // foot_radius
constexpr double kT = 0.002;     // foot_tolerance
constexpr double kC = 0.02;      // clearance
constexpr double kZ = 1.5;       // a cross-section mid-span
constexpr double kThick = 0.12;  // pressure_drop: the blunt edges' height

// The paper's middle part, as problems/middle.json defines it.
std::shared_ptr<const Solid> Middle() {
  return LoadProblem(testing::SourcePath("problems/middle.json")).solid;
}

// The section's circles (solids.cc, MakeCamberedSegment).
const double kR1 = (1.0 + 0.3 * 0.3) / (2 * 0.3);     // suction radius
const double kY1 = 0.3 - kR1;                         // its centre's y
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
// The span plane z = 3 and the pressure face at mid-chord (x = 0, y = -0.06).
const Side kPressureBelowCap{[](double d) { return Vec3(0, -0.06, 3.0 - d); },
                             2 * kR};
const Side kCapAbovePressure{[](double d) { return Vec3(0, -0.06 + d, 3.0); },
                             2 * kR};
const Side kSuctionBelowCap{[](double d) { return Vec3(0, 0.3, 3.0 - d); },
                            2 * kR};
const Side kCapBelowSuction{[](double d) { return Vec3(0, 0.3 - d, 3.0); },
                            2 * kR};

// The footprint at d lifted h off the face along its outward normal.
Vec3 Lift(const Solid& solid, const Side& side, double d, double h) {
  const Vec3 p = side.at(d);
  const Vec3 n = OutwardNormal(solid, p);
  return p + h * n;
}

// The smallest d (to 1e-12 m) at which a footprint lifted h keeps the
// tolerance, by bisection on the metric's FootDeviation (falling in d near
// the edge: the disc overhangs it less); NaN where even side.far does not
// (the lift and the face's own sagitta exceed the tolerance).
double DMin(const Solid& solid, const Side& side, double h) {
  double lo = 0.0, hi = side.far;
  EXPECT_GT(FootDeviation(solid, Lift(solid, side, lo, h), kR), kT);
  if (FootDeviation(solid, Lift(solid, side, hi, h), kR) > kT) return NAN;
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

// Flat trailing edge over the pressure corner: the interior angle is below
// 90 degrees, so a rim point e beyond it is e from the solid (the edge is its
// nearest point) and d_min = r - t there; the pressure arc (radius 8.36 m)
// is nearly flat, so the chord's depth is the flat wedge's d1 d2 sin(theta) /
// (d1 + d2) to the arc's sagitta over d, d^2 / (2 r2) = 1.4e-4 m.
TEST(RobotWedge, ChordAcrossThePressureCornerIsTheFlatWedges) {
  const std::shared_ptr<const Solid> solid = Middle();
  const double dt = kR - kT;
  EXPECT_NEAR(FootDeviation(*solid, BottomAt(dt), kR), kT, 1e-12);
  EXPECT_NEAR(DMin(*solid, kTrailingFromBottom, 0.0), dt, 1e-11);
  const double dp = DMin(*solid, kPressure, 0.0);
  const double theta = M_PI / 2 - std::atan(1.0 / (-kThick - kY2));
  const double flat = dt * dp * std::sin(theta) / (dt + dp);
  const double depth = SegmentDepth(*solid, BottomAt(dt), PressureAt(dp));
  EXPECT_NEAR(depth, flat, dp * dp / (2 * kR2));
  EXPECT_GT(depth, kC);
  std::cout << "pressure corner: theta " << theta * 180 / M_PI << " d_min "
            << dt << " " << dp << " depth " << depth << " flat " << flat
            << "\n";
}

// The least chord depth over footprint pairs across one edge, each foot at
// lift h in [0, 0.95 t] (nh levels, or h = 0 if nh is 1; a lifted foot
// deviates by at least h)
// and at d from d_min(h) to d_min(h) + span (nd + 1 points), chords within
// step_max 0.2 m. A pair off the grid is within half a d spacing and half
// an h spacing (plus 0.05 t) of a grid pair, and the depth is 1-Lipschitz in
// the chord's ends, so the true least is at most that much below.
double LeastDepth(const Solid& solid, const Side& sa, const Side& sb,
                  double span, int nd, int nh) {
  double least = INFINITY;
  double last_da = 0.0;
  for (int ia = 0; ia < nh; ++ia) {
    const double ha = nh > 1 ? 0.95 * kT * ia / (nh - 1) : 0.0;
    const double da0 = DMin(solid, sa, ha);
    if (std::isnan(da0)) continue;
    EXPECT_GE(da0, last_da);  // a lifted foot needs more room: d_min rises
    last_da = da0;
    for (int ib = 0; ib < nh; ++ib) {
      const double hb = nh > 1 ? 0.95 * kT * ib / (nh - 1) : 0.0;
      const double db0 = DMin(solid, sb, hb);
      if (std::isnan(db0)) continue;
      for (int ja = 0; ja <= nd; ++ja) {
        for (int jb = 0; jb <= nd; ++jb) {
          const Vec3 a = Lift(solid, sa, da0 + span * ja / nd, ha);
          const Vec3 b = Lift(solid, sb, db0 + span * jb / nd, hb);
          if ((a - b).norm() > 0.2) continue;
          least = std::min(least, SegmentDepth(solid, a, b));
        }
      }
    }
  }
  return least;
}

// The grid's bound below: half the d spacing, half the h spacing, 0.05 t.
double GridSlack(double span, int nd, int nh) {
  return 0.5 * span / nd + 0.5 * 0.95 * kT / (nh - 1) + 0.05 * kT;
}

// The goal is on the pressure face, the start is not: some step lands on it
// from another face. Across each of its edges (the flat trailing edge, by
// symmetry the leading edge, the span planes at mid-chord) and from the
// suction face straight over the trailing edge, every admissible pair runs
// deeper than the clearance, grid slack taken off: no plan at any N.
TEST(RobotWedge, NoStepOntoMiddlesPressureFaceKeepsTheClearance) {
  const std::shared_ptr<const Solid> solid = Middle();
  struct Edge {
    const char* name;
    Side a, b;
  };
  const Edge edges[] = {
      {"trailing edge | pressure", kTrailingFromBottom, kPressure},
      {"suction | pressure", kSuction, kPressure},
      {"span plane | pressure", kCapAbovePressure, kPressureBelowCap},
  };
  for (const Edge& e : edges) {
    // Near the edge finely; farther out coarsely (two lifts, 0 and 0.95 t).
    const double fine = LeastDepth(*solid, e.a, e.b, 0.02, 10, 5);
    const double coarse = LeastDepth(*solid, e.a, e.b, 0.1, 40, 2);
    EXPECT_GT(fine - GridSlack(0.02, 10, 5), kC) << e.name;
    EXPECT_GT(coarse - GridSlack(0.1, 40, 2), kC) << e.name;
    std::cout << e.name << ": least depth " << fine << " (fine), " << coarse
              << " (coarse)\n";
  }
}

// The suction corner alone is no obstacle: on the surface the least depth
// is just over the clearance, but feet lifted off it (which `outside`
// allows while the deviation stays within t) give a chord that keeps it.
TEST(RobotWedge, TheSuctionCornerAloneRulesNothingOut) {
  const std::shared_ptr<const Solid> solid = Middle();
  const double on_surface =
      LeastDepth(*solid, kSuction, kTrailingFromTop, 0.02, 10, 1);
  const double lifted =
      LeastDepth(*solid, kSuction, kTrailingFromTop, 0.02, 10, 5);
  const double span_edge =
      LeastDepth(*solid, kSuctionBelowCap, kCapBelowSuction, 0.02, 10, 5);
  EXPECT_GT(on_surface, kC);  // at both d_min: 0.19 mm over, within the slack
  EXPECT_LT(lifted, kC);
  std::cout << "suction | trailing edge: least depth " << on_surface
            << " (on the surface), " << lifted << " (lifted)\n"
            << "suction | span plane: " << span_edge << "\n";
}

}  // namespace
}  // namespace bladepath
