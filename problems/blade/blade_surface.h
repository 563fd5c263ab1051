#pragma once

#include <Eigen/Core>
#include <vector>

#include "problems/blade/blade_interp.h"
#include "problems/blade/blade_shape.h"
#include "problems/types.h"

namespace bladepath {

// The lofted outer surface of a blade (docs/blades.md, "Lofted surface"), in
// the blade root frame: x towards the suction side, y towards the trailing
// edge, z along the pitch axis. A section's in-plane point is
//   q = c(s) R(theta(s)) (y_a + o(s), x_a - p(s)),
//   R(theta) = [cos theta, sin theta; -sin theta, cos theta],
// with o the chord-normal offset (a chord fraction), the normalised airfoil
// x_a(phi) = (1 + cos phi) / 2 (phi in [0, 2 pi]: trailing edge over the
// suction side to the leading edge at phi = pi and back over the pressure side)
// and y_a(phi, s) = yhat(phi, s) + g(s) (1/2 - phi / 2 pi): g is the
// trailing-edge gap, yhat a cubic spline in phi on [0, 2 pi], periodic where
// the section closes smoothly (a circle) and otherwise clamped to y_a' = 0 at
// both ends (each side's own tangent at its trailing-edge corner: the spline
// is not wrapped round a corner). Every span quantity
// is a natural cubic spline over the stations, so the surface is C2 in (phi,
// s); a straight segment closes each section's blunt trailing edge. The
// section's plane (Plane) places q in the blade frame: windIO 1.x (and shapes
// of no version) as WISDEM does, in the plane z = z(s) at (x, y) = q + (r_x(s),
// r_y(s)), which Eval's points include; windIO 2.x at r(s) + M(s) (q, 0), M
// turning e_z into the reference axis' tangent (windIO 2.x's step 5), Eval's
// points then being the in-plane q alone.
class BladeSurface {
 public:
  static constexpr int kKnots = 256;     // phi knots per section
  static constexpr int kStations = 201;  // uniform span stations on [0, 1]
  // Span the surface extends past 0 and 1 at most (less where the chord
  // would shrink below half its end value).
  static constexpr double kMargin = 0.02;

  // Throws InputError naming `field` and the quantity on bad data.
  BladeSurface(const BladeOuterShape& shape, const std::string& field);

  // The section plane: the blade-frame point of in-plane point q is
  // r + M (q_x, q_y, 0); r, M and their span derivatives. Untilted (windIO
  // 1.x): M = I, r = (0, 0, z(s)).
  struct Plane {
    Vec3 r = Vec3::Zero(), r_s = Vec3::Zero(), r_ss = Vec3::Zero();
    Mat3 m = Mat3::Identity(), m_s = Mat3::Zero(), m_ss = Mat3::Zero();
  };
  Plane PlaneAt(double s) const;

  // The 2-D section point in its plane and its derivatives.
  struct Section {
    Eigen::Vector2d p, p_f, p_ff, p_s, p_fs, p_ss;  // f: phi
  };
  // Span quantities at s (ref_x and ref_y zero when tilted: the axis then
  // enters through `plane`).
  struct Frame {
    double s = 0.0;
    Sample1d chord, twist, pitch_axis, normal_offset, ref_x, ref_y, ref_z, gap;
    int station = 0;  // span interval
    double cos_t = 1.0, sin_t = 0.0;
    Plane plane;
  };
  Frame SpanFrame(double s) const;

  // Sections normal to the curved reference axis (windIO 2.x) or in planes
  // z = const.
  bool tilted() const { return tilted_; }
  // The blade-frame point of the in-plane point q of the section at f.s.
  Vec3 Place(const Frame& f, const Eigen::Vector2d& q) const {
    if (!tilted_) return Vec3(q.x(), q.y(), f.ref_z.v);
    return f.plane.r + f.plane.m.col(0) * q.x() + f.plane.m.col(1) * q.y();
  }
  // p's in-plane coordinates in the section plane at f.s (p projected onto
  // the plane): Place's inverse on the plane.
  Eigen::Vector2d InPlane(const Frame& f, const Vec3& p) const {
    if (!tilted_) return p.head<2>();
    const Vec3 e = p - f.plane.r;
    return Eigen::Vector2d(f.plane.m.col(0).dot(e), f.plane.m.col(1).dot(e));
  }
  // The reference axis point and the section plane's unit normal at f.s.
  Vec3 Axis(const Frame& f) const {
    if (!tilted_) return Vec3(f.ref_x.v, f.ref_y.v, f.ref_z.v);
    return f.plane.r;
  }
  Vec3 Normal(const Frame& f) const { return f.plane.m.col(2); }
  // The span s of the section plane through p: SpanAt(p_z) untilted, else
  // the root of n(s) . (p - r(s)) by Newton from SpanAt(p_z).
  double SectionSpan(const Vec3& p) const;

  Section Eval(double phi, double s) const { return Eval(phi, SpanFrame(s)); }
  Section Eval(double phi, const Frame& frame) const;
  // The trailing-edge segment's point at tau in [0, 1] (0 the pressure
  // side's trailing-edge point, 1 the suction side's) and its derivatives,
  // tau standing for phi (p_ff is 0).
  Section EvalSegment(double tau, const Frame& frame) const;
  // The point and its phi derivatives alone, for searches within a section:
  // the same numbers as Eval's p, p_f and p_ff, without the span derivatives.
  struct Curve {
    Eigen::Vector2d p, p_f, p_ff;
  };
  Curve EvalCurve(double phi, const Frame& frame) const;
  // Only the point, at knot k (0..kKnots; kKnots is phi = 2 pi).
  Eigen::Vector2d KnotPoint(const Frame& frame, int k) const;
  // KnotPoint at k = 0, stride, .., kKnots (stride divides kKnots) into
  // out[0 .. kKnots / stride], in one pass.
  void KnotPoints(const Frame& frame, int stride, Eigen::Vector2d* out) const;

  Sample1d Z(double s) const { return ref_z_.Eval(s); }
  // The span s at which the reference axis reaches height z (z(s) is
  // increasing): the section plane's span there when untilted.
  double SpanAt(double z) const;

  double s_min() const { return -margin_; }
  double s_max() const { return 1.0 + margin_; }
  // +1 if phi runs clockwise in (x, y), so the inward normal is (t_y, -t_x).
  double orientation() const { return orientation_; }
  double max_chord() const { return max_chord_; }
  static double KnotPhi(int k) { return 2.0 * M_PI * k / kKnots; }

 private:
  // The tilt and roll splines from the reference axis' PCHIP interpolants.
  void SetTilt(const Pchip& x, const Pchip& y, const Pchip& z,
               const std::string& field);

  double ds_ = 0.0;
  std::vector<double> stations_;
  NaturalSpline chord_, twist_, pitch_axis_, normal_offset_, ref_x_, ref_y_,
      ref_z_, gap_;
  // windIO 2.x: M = Ry(tilt_y) Rx(tilt_x) Rz(roll), angles splined.
  bool tilted_ = false, rolled_ = false;  // rolled_: some roll is not 0
  NaturalSpline tilt_x_, tilt_y_, roll_;
  // Per station j and knot k = 0..kKnots (index j * (kKnots + 1) + k):
  // yhat, its second derivative in phi, and the span second derivatives of
  // both.
  std::vector<double> v_, m_, v_ss_, m_ss_;
  double orientation_ = 1.0;
  double margin_ = kMargin;
  double max_chord_ = 0.0;
  std::vector<double> knot_x_;  // x_a at the knots 0..kKnots
};

}  // namespace bladepath
