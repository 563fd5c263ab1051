// The section planes of a blade surface: windIO 2.x's rotation M(s) that
// turns e_z into the reference axis' tangent (docs/blades.md, "Frame"), its
// span derivatives, and the span of the plane through a point.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "problems/blade/blade_surface.h"

namespace bladepath {
namespace {

// R(a(s)) about the unit axis k and its s-derivatives (Rodrigues: R = I +
// sin a K + (1 - cos a) K^2, K the cross-product matrix of k).
struct RotationJet {
  Mat3 r, r_s, r_ss;
};
RotationJet AxisRotation(const Vec3& k, const Sample1d& a) {
  Mat3 kx;
  kx << 0.0, -k.z(), k.y(), k.z(), 0.0, -k.x(), -k.y(), k.x(), 0.0;
  const Mat3 k2 = kx * kx;
  const double c = std::cos(a.v), s = std::sin(a.v);
  const Mat3 da = c * kx + s * k2;    // dR/da
  const Mat3 dda = -s * kx + c * k2;  // d2R/da2
  RotationJet out;
  out.r = Mat3::Identity() + s * kx + (1.0 - c) * k2;
  out.r_s = a.d1 * da;
  out.r_ss = a.d2 * da + a.d1 * a.d1 * dda;
  return out;
}

}  // namespace

void BladeSurface::SetTilt(const Pchip& px, const Pchip& py, const Pchip& pz,
                           const std::string& field) {
  // The tangent from the PCHIP derivatives of the reference axis at the
  // stations; M = Ry(b) Rx(a) turns e_z into it; the roll Rz(g) about the
  // section normal then takes out the turn about z that the two tilts add
  // (M(0, 1) = 0: the section's y axis, the chord at zero twist, keeps no x
  // component, as on a straight blade), windIO 2.x's twist correction.
  const int J = kStations;
  std::vector<double> a(J), b(J), g(J);
  for (int j = 0; j < J; ++j) {
    const double s = stations_[j];
    Vec3 t(px.Slope(s), py.Slope(s), pz.Slope(s));
    if (!(t.z() > 0.0) || !t.allFinite()) {
      throw InputError(field + ": reference_axis.z",
                       "must increase along the span");
    }
    t.normalize();
    a[j] = -std::asin(std::clamp(t.y(), -1.0, 1.0));
    b[j] = std::atan2(t.x(), t.z());
    g[j] = std::atan2(std::sin(b[j]) * std::sin(a[j]), std::cos(b[j]));
  }
  rolled_ = std::any_of(g.begin(), g.end(), [](double v) { return v != 0.0; });
  tilt_x_ = NaturalSpline(stations_, a);
  tilt_y_ = NaturalSpline(stations_, b);
  roll_ = NaturalSpline(stations_, g);
}

BladeSurface::Plane BladeSurface::PlaneAt(double s) const {
  Plane p;
  const Sample1d z = ref_z_.Eval(s);
  if (!tilted_) {
    p.r.z() = z.v;
    p.r_s.z() = z.d1;
    p.r_ss.z() = z.d2;
    return p;
  }
  const Sample1d x = ref_x_.Eval(s), y = ref_y_.Eval(s);
  p.r << x.v, y.v, z.v;
  p.r_s << x.d1, y.d1, z.d1;
  p.r_ss << x.d2, y.d2, z.d2;
  // Ry(b) Rx(a) and its a and b derivatives in closed form.
  const Sample1d a = tilt_x_.Eval(s), b = tilt_y_.Eval(s);
  const double ca = std::cos(a.v), sa = std::sin(a.v);
  const double cb = std::cos(b.v), sb = std::sin(b.v);
  Mat3 m, m_a, m_b, m_aa, m_ab, m_bb;
  m << cb, sb * sa, sb * ca, 0.0, ca, -sa, -sb, cb * sa, cb * ca;
  m_a << 0.0, sb * ca, -sb * sa, 0.0, -sa, -ca, 0.0, cb * ca, -cb * sa;
  m_b << -sb, cb * sa, cb * ca, 0.0, 0.0, 0.0, -cb, -sb * sa, -sb * ca;
  m_aa << 0.0, -sb * sa, -sb * ca, 0.0, -ca, sa, 0.0, -cb * sa, -cb * ca;
  m_ab << 0.0, cb * ca, -cb * sa, 0.0, 0.0, 0.0, 0.0, -sb * ca, sb * sa;
  m_bb << -cb, -sb * sa, -sb * ca, 0.0, 0.0, 0.0, sb, -cb * sa, -cb * ca;
  const Mat3 ab_s = a.d1 * m_a + b.d1 * m_b;
  const Mat3 ab_ss = a.d2 * m_a + b.d2 * m_b + (a.d1 * a.d1) * m_aa +
                     (2.0 * a.d1 * b.d1) * m_ab + (b.d1 * b.d1) * m_bb;
  if (!rolled_) {  // an axis curved in one plane: no roll
    p.m = m;
    p.m_s = ab_s;
    p.m_ss = ab_ss;
    return p;
  }
  const RotationJet C = AxisRotation(Vec3::UnitZ(), roll_.Eval(s));
  p.m = m * C.r;
  p.m_s = ab_s * C.r + m * C.r_s;
  p.m_ss = ab_ss * C.r + 2.0 * ab_s * C.r_s + m * C.r_ss;
  return p;
}

double BladeSurface::SectionSpan(const Vec3& p) const {
  double s = SpanAt(p.z());
  if (!tilted_) return s;
  // g(s) = n(s) . (p - r(s)), g' = n' . (p - r) - n . r' < 0 within the
  // axis' radius of curvature.
  // n = Ry(b) Rx(a) e_z in closed form (the roll leaves it).
  for (int it = 0; it < 50; ++it) {
    const Sample1d x = ref_x_.Eval(s), y = ref_y_.Eval(s), z = ref_z_.Eval(s);
    const Sample1d a = tilt_x_.Eval(s), b = tilt_y_.Eval(s);
    const double ca = std::cos(a.v), sa = std::sin(a.v);
    const double cb = std::cos(b.v), sb = std::sin(b.v);
    const Vec3 n(ca * sb, -sa, ca * cb);
    const Vec3 n_s = a.d1 * Vec3(-sa * sb, -ca, -sa * cb) +
                     b.d1 * Vec3(ca * cb, 0.0, -ca * sb);
    const Vec3 e = p - Vec3(x.v, y.v, z.v);
    const double g = n.dot(e);
    const double g_s = n_s.dot(e) - n.dot(Vec3(x.d1, y.d1, z.d1));
    if (!(g_s < 0.0)) break;
    const double step = g / g_s;
    s -= step;
    if (std::abs(step) <= 1e-14 * (1.0 + std::abs(s))) break;
  }
  return s;
}

}  // namespace bladepath
