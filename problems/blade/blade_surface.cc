#include "problems/blade/blade_surface.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "problems/blade/airfoil_blend.h"
#include "problems/blade/airfoil_knots.h"

namespace bladepath {
namespace {

constexpr int K = BladeSurface::kKnots;
constexpr int KP = K + 1;  // knots 0..K stored per station

// A section whose sides leave their trailing-edge points in one direction
// (within 30 degrees over the first knot interval, as a circle's do) across
// a gap no longer than either side's first knot interval is one smooth
// curve, its gap (if any) taken out linearly, and is splined periodically:
// a blend next to the root circle has such a blunt edge, whose side y(x)
// the clamp (y_a' = 0 at phi = 0) cannot follow. Any other trailing edge is
// a corner (a wider blunt edge drawn with steep ends, as FX77-W-400's,
// included).
bool SmoothlyClosed(const std::vector<double>& y,
                    const std::vector<double>& x) {
  const double ax = x[1] - x[0], ay = y[1] - y[0];
  const double bx = x[K] - x[K - 1], by = y[K] - y[K - 1];
  const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
  if (!(std::abs(y[0] - y[K]) <= std::min(la, lb))) return false;
  return ax * bx + ay * by > std::cos(M_PI / 6.0) * la * lb;
}

Pchip CurvePchip(const SpanCurve& c, const std::string& field) {
  if (c.grid.empty()) throw InputError(field, "missing or empty");
  for (size_t i = 0; i < c.grid.size(); ++i) {
    if (!std::isfinite(c.grid[i]) ||
        (i < c.values.size() && !std::isfinite(c.values[i]))) {
      throw InputError(field, "values must be finite numbers");
    }
  }
  try {
    return Pchip(c.grid, c.values);
  } catch (const std::invalid_argument& e) {
    throw InputError(field, e.what());
  }
}

// windIO 2.x: the section blended at relative thickness r by arc length,
// at the knots; its sides must not cross (knot k and kKnots - k share x).
std::vector<double> BlendedAtKnots(const ArcBlend& blend, double r, double s,
                                   const std::string& field) {
  std::ostringstream where;
  where << field << ": airfoils blended at span " << s
        << " (relative thickness " << r << ")";
  const std::vector<double> y =
      AirfoilAtKnots(blend.Section(r, where.str()), K, where.str());
  for (int k = 0; k < K / 2; ++k) {
    // A closed trailing edge may come out open by round-off either way.
    if (!(y[k] - y[K - k] >= -1e-9) || (k > 0 && !(y[k] > y[K - k]))) {
      std::ostringstream at;
      at << "the suction and pressure sides cross at x/c = "
         << 0.5 * (1.0 + std::cos(BladeSurface::KnotPhi(k)));
      throw InputError(where.str(), at.str());
    }
  }
  return y;
}

std::vector<double> Column(const std::vector<double>& grid, int k,
                           int stations) {
  std::vector<double> c(stations);
  for (int j = 0; j < stations; ++j) c[j] = grid[j * KP + k];
  return c;
}

}  // namespace

BladeSurface::BladeSurface(const BladeOuterShape& shape,
                           const std::string& field) {
  const int J = kStations;
  ds_ = 1.0 / (J - 1);
  for (int k = 0; k <= K; ++k)
    knot_x_.push_back(0.5 * (1.0 + std::cos(KnotPhi(k))));
  stations_.resize(J);
  for (int j = 0; j < J; ++j) stations_[j] = j * ds_;

  // Span quantities: PCHIP on their own grids (WISDEM), sampled at the
  // stations, then natural cubic splines through the samples (C2).
  auto spline_of = [&](const SpanCurve& c, const std::string& name) {
    const Pchip p = CurvePchip(c, field + ": " + name);
    std::vector<double> v(J);
    for (int j = 0; j < J; ++j) v[j] = p(stations_[j]);
    return v;
  };
  const std::vector<double> chord = spline_of(shape.chord, "chord");
  for (double c : chord) {
    if (!(c > 0.0)) throw InputError(field + ": chord", "must be positive");
    max_chord_ = std::max(max_chord_, c);
  }
  const std::vector<double> rz = spline_of(shape.ref_z, "reference_axis.z");
  for (int j = 0; j + 1 < J; ++j) {
    if (!(rz[j + 1] > rz[j])) {
      throw InputError(field + ": reference_axis.z",
                       "must increase along the span");
    }
  }
  chord_ = NaturalSpline(stations_, chord);
  twist_ = NaturalSpline(stations_, spline_of(shape.twist, "twist"));
  pitch_axis_ =
      NaturalSpline(stations_, spline_of(shape.pitch_axis, "pitch_axis"));
  normal_offset_ = NaturalSpline(
      stations_, shape.normal_offset.grid.empty()
                     ? std::vector<double>(J, 0.0)
                     : spline_of(shape.normal_offset, "section_offset_x"));
  ref_x_ = NaturalSpline(stations_, spline_of(shape.ref_x, "reference_axis.x"));
  ref_y_ = NaturalSpline(stations_, spline_of(shape.ref_y, "reference_axis.y"));
  ref_z_ = NaturalSpline(stations_, rz);
  // The linear extension must keep the sections sound: a tip chord that
  // falls steeply would soon pass zero.
  while (margin_ > 1e-6 &&
         !(chord_.Eval(-margin_).v > 0.5 * chord.front() &&
           chord_.Eval(1.0 + margin_).v > 0.5 * chord.back())) {
    margin_ *= 0.5;
  }
  for (double s : {s_min(), 0.5 * ds_, 1.0 - 0.5 * ds_, s_max()}) {
    if (!(ref_z_.Eval(s).d1 > 0.0)) {
      throw InputError(field + ": reference_axis.z",
                       "must increase along the span");
    }
    if (!(chord_.Eval(s).v > 0.0)) {
      throw InputError(field + ": chord", "must be positive");
    }
  }

  tilted_ = shape.windio_major >= 2;
  if (tilted_) {
    SetTilt(CurvePchip(shape.ref_x, field + ": reference_axis.x"),
            CurvePchip(shape.ref_y, field + ": reference_axis.y"),
            CurvePchip(shape.ref_z, field + ": reference_axis.z"), field);
  }

  // Airfoils: at the knots, then blended by relative thickness at each
  // knot's fixed x (chord-wise, WISDEM's convention for windIO 1.x) with one
  // pair of weights per section; windIO 2.x blends them by arc length
  // instead (airfoil_blend.h), then takes the section to the knots.
  if (shape.airfoil_span.empty() ||
      shape.airfoil_span.size() != shape.airfoil_names.size()) {
    throw InputError(field + ": airfoil_position",
                     "needs as many airfoil names as span positions");
  }
  std::map<std::string, const AirfoilShape*> library;
  for (const AirfoilShape& a : shape.airfoils) library[a.name] = &a;
  std::vector<double> used_r;
  std::map<double, std::vector<double>> by_r;  // first airfoil of each t/c
  std::map<double, const AirfoilShape*> first_of_r;
  for (size_t i = 0; i < shape.airfoil_names.size(); ++i) {
    const auto it = library.find(shape.airfoil_names[i]);
    const std::string af = field + ": airfoils[" + shape.airfoil_names[i] + "]";
    if (it == library.end()) throw InputError(af, "not in the airfoil list");
    const double r = it->second->relative_thickness;
    if (!(r > 0.0) || !std::isfinite(r)) {
      throw InputError(af + ".relative_thickness", "must be positive");
    }
    used_r.push_back(r);
    if (!by_r.count(r)) {
      by_r[r] = AirfoilAtKnots(*it->second, K, af);
      first_of_r[r] = it->second;
    }
  }
  const Pchip r_of_s = shape.rthick.grid.empty()
                           ? CurvePchip({shape.airfoil_span, used_r},
                                        field + ": airfoil_position")
                           : CurvePchip(shape.rthick, field + ": rthick");
  std::vector<double> r_knots;
  std::vector<std::vector<double>> y_knots(K + 1);
  for (const auto& [r, ys] : by_r) {
    r_knots.push_back(r);
    for (int k = 0; k <= K; ++k) y_knots[k].push_back(ys[k]);
  }
  std::unique_ptr<ArcBlend> arc;
  if (shape.windio_major == 2) {
    std::vector<const AirfoilShape*> airfoils;
    for (const auto& entry : first_of_r) airfoils.push_back(entry.second);
    arc = std::make_unique<ArcBlend>(r_knots, airfoils, field + ": airfoils");
  }

  v_.assign(J * KP, 0.0);
  m_.assign(J * KP, 0.0);
  std::vector<double> gap(J);
  const double h = 2.0 * M_PI / K;
  for (int j = 0; j < J; ++j) {
    const double r = r_of_s(stations_[j]);
    std::vector<double> y(K + 1);
    if (arc) {
      y = BlendedAtKnots(*arc, r, stations_[j], field);
    } else {
      // One pair of weights for every knot (BlendWeights, as in 2.x): PCHIP
      // per knot limits each knot's slopes in r on its own, and where the
      // airfoils' values cross (the root circle's y = 0 at x = 1 against a
      // blunt edge) neighbouring knots get different weights: IEA-15 1.x's
      // suction side then dents at knot 1 (a 13 deg corner at s = 0.174).
      const BlendWeight w = BlendWeights(r_knots, r);
      for (int k = 0; k <= K; ++k) {
        y[k] = w.Of([&](size_t i) { return y_knots[k][i]; });
      }
    }
    gap[j] = y[0] - y[K];
    std::vector<double> yhat(K + 1);
    for (int k = 0; k <= K; ++k) {
      yhat[k] = y[k] - gap[j] * (0.5 - double(k) / K);
    }
    std::vector<double> m;
    if (SmoothlyClosed(y, knot_x_)) {
      m = PeriodicSecondDerivatives(
          std::vector<double>(yhat.begin(), yhat.end() - 1), h);
      m.push_back(m.front());
      yhat[K] = yhat[0];
    } else {
      // A trailing-edge corner: each side reaches it with its own finite
      // slope dy/dx, so y_a(phi) = y(x_a(phi)) has y_a' = 0 there (x_a' = 0):
      // the spline is clamped to that, not wrapped round the corner.
      const double d = gap[j] / (2.0 * M_PI);
      m = ClampedSecondDerivatives(yhat, h, d, d);
    }
    std::copy(yhat.begin(), yhat.end(), v_.begin() + j * KP);
    std::copy(m.begin(), m.end(), m_.begin() + j * KP);
  }
  gap_ = NaturalSpline(stations_, gap);
  v_ss_.assign(J * KP, 0.0);
  m_ss_.assign(J * KP, 0.0);
  for (int k = 0; k <= K; ++k) {
    const std::vector<double> a =
        NaturalSecondDerivatives(stations_, Column(v_, k, J));
    const std::vector<double> b =
        NaturalSecondDerivatives(stations_, Column(m_, k, J));
    for (int j = 0; j < J; ++j) {
      v_ss_[j * KP + k] = a[j];
      m_ss_[j * KP + k] = b[j];
    }
  }
  // Orientation from the signed area of the mid-span section.
  const Frame f = SpanFrame(0.5);
  double area = 0.0;
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector2d a = KnotPoint(f, k), b = KnotPoint(f, k + 1);
    area += a.x() * b.y() - b.x() * a.y();
  }
  orientation_ = area < 0.0 ? 1.0 : -1.0;
}

BladeSurface::Frame BladeSurface::SpanFrame(double s) const {
  Frame f;
  f.s = s;
  f.chord = chord_.Eval(s);
  f.twist = twist_.Eval(s);
  f.pitch_axis = pitch_axis_.Eval(s);
  f.normal_offset = normal_offset_.Eval(s);
  f.ref_x = ref_x_.Eval(s);
  f.ref_y = ref_y_.Eval(s);
  f.ref_z = ref_z_.Eval(s);
  f.gap = gap_.Eval(s);
  // Clamped in double: a far or NaN s must not reach the int conversion.
  const double station = std::floor(s / ds_);
  f.station = station >= kStations - 2 ? kStations - 2
              : station > 0.0          ? static_cast<int>(station)
                                       : 0;
  f.cos_t = std::cos(f.twist.v);
  f.sin_t = std::sin(f.twist.v);
  if (tilted_) {
    f.plane = PlaneAt(s);
    f.ref_x = f.ref_y = Sample1d{};  // the axis enters through the plane
  } else {
    f.plane.r.z() = f.ref_z.v;
    f.plane.r_s.z() = f.ref_z.d1;
    f.plane.r_ss.z() = f.ref_z.d2;
  }
  return f;
}

namespace {

// A knot series along the span at s: the natural spline's interval j,
// extended linearly beyond the ends.
Sample1d SpanSample(const std::vector<double>& v, const std::vector<double>& m,
                    int j, int k, double ds, double s) {
  const double s0 = j * ds;
  const int a = j * KP + k, b = (j + 1) * KP + k;
  const double end = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
  Sample1d out = CubicOnInterval(s0, ds, v[a], v[b], m[a], m[b], end);
  if (end != s) {
    out.v += out.d1 * (s - end);
    out.d2 = 0.0;
  }
  return out;
}

// SpanSample's value alone (the slope only where it is extended).
inline double SpanValue(const std::vector<double>& v,
                        const std::vector<double>& m, int j, int k, double ds,
                        double s) {
  if (s < 0.0 || s > 1.0) return SpanSample(v, m, j, k, ds, s).v;
  const int a = j * KP + k, b = (j + 1) * KP + k;
  return CubicValueOnInterval(j * ds, ds, v[a], v[b], m[a], m[b], s);
}

Eigen::Vector2d Rot(double c, double s, const Eigen::Vector2d& w) {
  return {c * w[0] + s * w[1], -s * w[0] + c * w[1]};
}
Eigen::Vector2d RotT(double c, double s, const Eigen::Vector2d& w) {
  return {-s * w[0] + c * w[1], -c * w[0] - s * w[1]};
}

}  // namespace

Eigen::Vector2d BladeSurface::KnotPoint(const Frame& f, int k) const {
  const double v = SpanValue(v_, v_ss_, f.station, k, ds_, f.s);
  const double ya = v + f.gap.v * (0.5 - double(k) / K);
  const Eigen::Vector2d w(ya + f.normal_offset.v, knot_x_[k] - f.pitch_axis.v);
  return Eigen::Vector2d(f.ref_x.v, f.ref_y.v) +
         f.chord.v * Rot(f.cos_t, f.sin_t, w);
}

void BladeSurface::KnotPoints(const Frame& f, int stride,
                              Eigen::Vector2d* out) const {
  const double s = f.s;
  if (s < 0.0 || s > 1.0) {  // the extensions: KnotPoint as it is
    for (int k = 0, i = 0; k <= K; k += stride, ++i) out[i] = KnotPoint(f, k);
    return;
  }
  // KnotPoint's arithmetic, with what does not depend on k taken out of the
  // loop (the results are the same to the bit:
  // tests/problems/blade/blade_eval_test.cc).
  const int j = f.station;
  const double* v0 = v_.data() + j * KP;
  const double* v1 = v0 + KP;
  const double* m0 = v_ss_.data() + j * KP;
  const double* m1 = m0 + KP;
  const double b = (s - j * ds_) / ds_, a = 1.0 - b;
  const double ca = a * a * a - a, cb = b * b * b - b;
  const double gap = f.gap.v, pitch = f.pitch_axis.v, chord = f.chord.v;
  const double normal = f.normal_offset.v;
  const double ct = f.cos_t, st = f.sin_t, rx = f.ref_x.v, ry = f.ref_y.v;
  for (int k = 0, i = 0; k <= K; k += stride, ++i) {
    const double v =
        a * v0[k] + b * v1[k] + (ca * m0[k] + cb * m1[k]) * ds_ * ds_ / 6.0;
    const double w0 = v + gap * (0.5 - double(k) / K) + normal;
    const double w1 = knot_x_[k] - pitch;
    out[i] = Eigen::Vector2d(rx + chord * (ct * w0 + st * w1),
                             ry + chord * (-st * w0 + ct * w1));
  }
}

BladeSurface::Section BladeSurface::Eval(double phi, const Frame& f) const {
  const double s = f.s;
  const double h = 2.0 * M_PI / K;
  const int k = std::clamp(static_cast<int>(std::floor(phi / h)), 0, K - 1);
  const int k1 = k + 1;
  const int j = f.station;
  const Sample1d v0 = SpanSample(v_, v_ss_, j, k, ds_, s);
  const Sample1d v1 = SpanSample(v_, v_ss_, j, k1, ds_, s);
  const Sample1d m0 = SpanSample(m_, m_ss_, j, k, ds_, s);
  const Sample1d m1 = SpanSample(m_, m_ss_, j, k1, ds_, s);
  const double x0 = k * h;
  // yhat and its phi derivatives from the span value, slope and curvature
  // of the four knot series (the spline in phi is linear in them).
  const Sample1d y = CubicOnInterval(x0, h, v0.v, v1.v, m0.v, m1.v, phi);
  const Sample1d y_s = CubicOnInterval(x0, h, v0.d1, v1.d1, m0.d1, m1.d1, phi);
  const Sample1d y_ss = CubicOnInterval(x0, h, v0.d2, v1.d2, m0.d2, m1.d2, phi);
  const double lin = 0.5 - phi / (2.0 * M_PI);
  const double ya = y.v + f.gap.v * lin;
  const double ya_f = y.d1 - f.gap.v / (2.0 * M_PI);
  const double ya_ff = y.d2;
  const double ya_s = y_s.v + f.gap.d1 * lin;
  const double ya_fs = y_s.d1 - f.gap.d1 / (2.0 * M_PI);
  const double ya_ss = y_ss.v + f.gap.d2 * lin;
  const double xa = 0.5 * (1.0 + std::cos(phi));
  const double xa_f = -0.5 * std::sin(phi), xa_ff = -0.5 * std::cos(phi);
  const double pa = f.pitch_axis.v, pa_s = f.pitch_axis.d1,
               pa_ss = f.pitch_axis.d2;
  const Sample1d& q = f.normal_offset;
  const Eigen::Vector2d w(ya + q.v, xa - pa), w_f(ya_f, xa_f),
      w_ff(ya_ff, xa_ff);
  const Eigen::Vector2d w_s(ya_s + q.d1, -pa_s), w_fs(ya_fs, 0.0),
      w_ss(ya_ss + q.d2, -pa_ss);
  const double c = f.chord.v, c1 = f.chord.d1, c2 = f.chord.d2;
  const double t1 = f.twist.d1, t2 = f.twist.d2;
  const double ct = f.cos_t, st = f.sin_t;
  Section out;
  out.p = Eigen::Vector2d(f.ref_x.v, f.ref_y.v) + c * Rot(ct, st, w);
  out.p_f = c * Rot(ct, st, w_f);
  out.p_ff = c * Rot(ct, st, w_ff);
  out.p_s = Eigen::Vector2d(f.ref_x.d1, f.ref_y.d1) + c1 * Rot(ct, st, w) +
            c * t1 * RotT(ct, st, w) + c * Rot(ct, st, w_s);
  out.p_fs = c1 * Rot(ct, st, w_f) + c * t1 * RotT(ct, st, w_f) +
             c * Rot(ct, st, w_fs);
  out.p_ss = Eigen::Vector2d(f.ref_x.d2, f.ref_y.d2) + c2 * Rot(ct, st, w) +
             2.0 * c1 * t1 * RotT(ct, st, w) + 2.0 * c1 * Rot(ct, st, w_s) +
             c * t2 * RotT(ct, st, w) - c * t1 * t1 * Rot(ct, st, w) +
             2.0 * c * t1 * RotT(ct, st, w_s) + c * Rot(ct, st, w_ss);
  return out;
}

BladeSurface::Section BladeSurface::EvalSegment(double tau,
                                                const Frame& f) const {
  const Section a = Eval(0.0, f), b = Eval(2.0 * M_PI, f);
  Section out;
  out.p = b.p + tau * (a.p - b.p);
  out.p_f = a.p - b.p;
  out.p_ff.setZero();
  out.p_s = b.p_s + tau * (a.p_s - b.p_s);
  out.p_fs = a.p_s - b.p_s;
  out.p_ss = b.p_ss + tau * (a.p_ss - b.p_ss);
  return out;
}

BladeSurface::Curve BladeSurface::EvalCurve(double phi, const Frame& f) const {
  const double s = f.s;
  const double h = 2.0 * M_PI / K;
  const int k = std::clamp(static_cast<int>(std::floor(phi / h)), 0, K - 1);
  const int k1 = k + 1;
  const int j = f.station;
  const double v0 = SpanValue(v_, v_ss_, j, k, ds_, s);
  const double v1 = SpanValue(v_, v_ss_, j, k1, ds_, s);
  const double m0 = SpanValue(m_, m_ss_, j, k, ds_, s);
  const double m1 = SpanValue(m_, m_ss_, j, k1, ds_, s);
  const Sample1d y = CubicOnInterval(k * h, h, v0, v1, m0, m1, phi);
  const double lin = 0.5 - phi / (2.0 * M_PI);
  const double ya = y.v + f.gap.v * lin;
  const double ya_f = y.d1 - f.gap.v / (2.0 * M_PI);
  const double xa = 0.5 * (1.0 + std::cos(phi));
  const double xa_f = -0.5 * std::sin(phi), xa_ff = -0.5 * std::cos(phi);
  const Eigen::Vector2d w(ya + f.normal_offset.v, xa - f.pitch_axis.v),
      w_f(ya_f, xa_f), w_ff(y.d2, xa_ff);
  const double c = f.chord.v, ct = f.cos_t, st = f.sin_t;
  Curve out;
  out.p = Eigen::Vector2d(f.ref_x.v, f.ref_y.v) + c * Rot(ct, st, w);
  out.p_f = c * Rot(ct, st, w_f);
  out.p_ff = c * Rot(ct, st, w_ff);
  return out;
}

double BladeSurface::SpanAt(double z) const {
  // Newton on the increasing cubic from the linear estimate of its interval.
  const double z0 = ref_z_.Eval(0.0).v, z1 = ref_z_.Eval(1.0).v;
  double s = (z - z0) / (z1 - z0);
  for (int it = 0; it < 50; ++it) {
    const Sample1d zs = ref_z_.Eval(s);
    const double step = (zs.v - z) / zs.d1;
    s -= step;
    if (std::abs(step) <= 1e-14 * (1.0 + std::abs(s))) break;
  }
  return s;
}

}  // namespace bladepath
