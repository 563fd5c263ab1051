#include "problems/blade/blade_curvature.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace bladepath {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

double ChordFraction(double phi) { return 0.5 * (1.0 + std::cos(phi)); }

// The lattice's span stations within [s0, s1] (a station on an end counts:
// 1e-9 of a station's spacing absorbs the ends' rounding).
std::vector<double> Stations(double s0, double s1, int per_unit) {
  std::vector<double> s;
  const double eps = 1e-9;
  const long lo = static_cast<long>(std::ceil(s0 * per_unit - eps));
  const long hi = static_cast<long>(std::floor(s1 * per_unit + eps));
  for (long j = lo; j <= hi; ++j) s.push_back(double(j) / per_unit);
  return s;
}

}  // namespace

std::vector<LatticePoint> CurvatureLatticePoints(double s0, double s1,
                                                 const CurvatureLattice& l) {
  std::vector<LatticePoint> out;
  for (double s : Stations(s0, s1, l.spans_per_unit)) {
    for (int side = 0; side < 2; ++side) {
      for (int i = 0; i <= l.points_per_side; ++i) {
        const double f = double(i) / l.points_per_side;
        const double phi = side == 0 ? kPi * (1.0 - f) : kPi * (1.0 + f);
        if (ChordFraction(phi) > 1.0 - l.te_band) continue;
        out.push_back({s, phi, side});
      }
    }
  }
  return out;
}

std::vector<SideCurvature> SideCurvatures(const BladeLoftFace& loft, double s0,
                                          double s1,
                                          const CurvatureLattice& lattice) {
  std::vector<SideCurvature> out(2);
  for (int side = 0; side < 2; ++side) {
    SideCurvature& c = out[side];
    c.side = side == 0 ? "suction" : "pressure";
    c.min.k = kInf;
    c.max.k = -kInf;
    c.min.side = c.max.side = c.side;
  }
  for (const LatticePoint& q : CurvatureLatticePoints(s0, s1, lattice)) {
    const Vec3 p = loft.SurfacePoint(q.phi, q.s);
    const Eigen::Vector2d kappa = PrincipalCurvatures(loft, p);
    if (!kappa.allFinite()) continue;
    SideCurvature& c = out[q.side];
    ++c.samples;
    if (kappa[0] < c.min.k)
      c.min = {kappa[0], q.s, ChordFraction(q.phi), c.side};
    if (kappa[1] > c.max.k)
      c.max = {kappa[1], q.s, ChordFraction(q.phi), c.side};
  }
  for (SideCurvature& c : out) {
    if (c.samples == 0) c.min.k = c.max.k = 0.0;
    c.min.k += 0.0;  // no "-0" in tables
    c.max.k += 0.0;
  }
  return out;
}

TrailingEdgeCorners TrailingEdgeCornersOf(const BladeLoftFace& loft, double s0,
                                          double s1,
                                          const CurvatureLattice& lattice) {
  const BladeSurface& S = loft.surface();
  TrailingEdgeCorners t;
  t.gap_min = t.angle_min = kInf;
  t.gap_max = t.angle_max = -kInf;
  auto angle = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b)) *
           180.0 / kPi;
  };
  for (double s : Stations(s0, s1, lattice.spans_per_unit)) {
    const BladeSurface::Frame f = S.SpanFrame(s);
    const BladeSurface::Curve a = S.EvalCurve(0.0, f);        // suction
    const BladeSurface::Curve b = S.EvalCurve(2.0 * kPi, f);  // pressure
    // Each side's own direction from its corner: the secant over an eighth
    // of the first knot interval (where the spline is clamped, p_phi = 0 at
    // the corner and the side leaves it along p_phi_phi, the secant's
    // direction to O(phi^2)). Between a periodic and a clamped station the
    // span splines leave a tiny p_phi at the corner, a turn over phi ~
    // |p_phi| / |p_phi_phi| (1e-5 at s = 0.186 on IEA-15 2.0) that the
    // secant steps over.
    const double step = BladeSurface::KnotPhi(1) / 8.0;
    const Eigen::Vector2d into_a = (S.EvalCurve(step, f).p - a.p).normalized();
    const Eigen::Vector2d into_b =
        (S.EvalCurve(2.0 * kPi - step, f).p - b.p).normalized();
    const double gap = (a.p - b.p).norm();
    t.gap_min = std::min(t.gap_min, gap);
    t.gap_max = std::max(t.gap_max, gap);
    double angles[2];
    int n = 0;
    // A gap below 0.1 % of the chord is no segment the data resolve: its
    // direction would be round-off, so the corner is the sides' own.
    if (gap <= 1e-3 * f.chord.v) {
      t.sharp_somewhere = true;
      angles[n++] = angle(into_a, into_b);
    } else {
      const Eigen::Vector2d seg = (b.p - a.p) / gap;  // suction to pressure
      angles[n++] = angle(into_a, seg);
      angles[n++] = angle(into_b, -seg);
    }
    for (int i = 0; i < n; ++i) {
      if (angles[i] < t.angle_min) t.s_angle_min = s;
      t.angle_min = std::min(t.angle_min, angles[i]);
      t.angle_max = std::max(t.angle_max, angles[i]);
    }
    ++t.stations;
  }
  return t;
}

CurvatureExtreme SurfaceCoordinatesOf(const BladeLoftFace& loft,
                                      const Vec3& p) {
  const BladeSurface& S = loft.surface();
  const double s = S.SectionSpan(p);
  const BladeSurface::Frame f = S.SpanFrame(s);
  const BladeLoftFace::InPlane hit = loft.NearestInPlane(S.InPlane(f, p), f);
  CurvatureExtreme e;
  e.s = s;
  if (hit.kind == BladeLoftFace::Kind::kSide) {
    e.x_c = ChordFraction(hit.t);
    e.side = hit.t <= kPi ? "suction" : "pressure";
  } else {
    e.x_c = 1.0;
    e.side = "trailing edge";
  }
  return e;
}

std::vector<Vec3> BladeLoftFace::CurvatureSamples(const Vec3& lo,
                                                  const Vec3& hi) const {
  // Sections are planar with a bounded tilt: a margin of the widest chord in
  // z keeps every section that can meet the box; the caller keeps the
  // points on its solid.
  const BladeSurface& S = surface();
  const double pad = S.max_chord();
  const double s0 = std::max(0.0, S.SpanAt(lo.z() - pad));
  const double s1 = std::min(1.0, S.SpanAt(hi.z() + pad));
  std::vector<Vec3> out;
  for (const LatticePoint& q :
       CurvatureLatticePoints(s0, s1, CurvatureLattice{})) {
    const Vec3 p = SurfacePoint(q.phi, q.s);
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all()) {
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace bladepath
