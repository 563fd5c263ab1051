#include "problems/blade/blade_loft.h"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace bladepath {
namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
constexpr int K = BladeSurface::kKnots;
constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kStride = 4;  // knots between in-plane coarse samples

// Inward normal of a unit tangent t for the section's orientation o.
Vec2 Inward(double o, const Vec2& t) { return o * Vec2(t.y(), -t.x()); }

// At a trailing-edge corner where the phi spline is clamped, p_phi = 0: the
// side leaves the corner (phi = 0) or reaches it (2 pi) along p_phi_phi.
bool ClampedCorner(const Vec2& p_f, const Vec2& p_ff) {
  return p_f.norm() <= 1e-6 * p_ff.norm();
}

// The side's unit tangent (phi increasing) at its corner at phi = 0 or 2 pi.
Vec2 CornerTangent(const Vec2& p_f, const Vec2& p_ff, bool at_end) {
  if (!ClampedCorner(p_f, p_ff)) return p_f.normalized();
  return (at_end ? -p_ff : p_ff).normalized();
}

// d/dx of the unit vector v / |v| given dv/dx.
Vec2 UnitDerivative(const Vec2& unit, double norm, const Vec2& dv) {
  return (dv - unit * unit.dot(dv)) / norm;
}

unsigned long long NextFaceId() {
  static std::atomic<unsigned long long> next{1};
  return next.fetch_add(1);
}

}  // namespace

BladeLoftFace::BladeLoftFace(std::string name,
                             std::shared_ptr<const BladeSurface> surface)
    : Face(std::move(name)), surface_(std::move(surface)), id_(NextFaceId()) {
  const int J = BladeSurface::kStations;
  grid_.reserve(J * kGridPerStation);
  for (int j = 0; j < J; ++j) {
    const double s = double(j) / (J - 1);
    const BladeSurface::Frame f = surface_->SpanFrame(s);
    const size_t first = grid_.size();
    for (int k = 0; k <= K; k += 2) {
      grid_.push_back(surface_->Place(f, surface_->KnotPoint(f, k)));
    }
    const Vec2 a = surface_->KnotPoint(f, 0), b = surface_->KnotPoint(f, K);
    for (int i = 1; i <= 3; ++i) {
      grid_.push_back(surface_->Place(f, b + 0.25 * i * (a - b)));
    }
    double lo = kInf, hi = -kInf;
    for (size_t i = first; i < grid_.size(); ++i) {
      lo = std::min(lo, grid_[i].z());
      hi = std::max(hi, grid_[i].z());
    }
    grid_z_.emplace_back(lo, hi);
  }
}

Vec3 BladeLoftFace::SurfacePoint(double phi, double s) const {
  const BladeSurface::Frame f = surface_->SpanFrame(s);
  return surface_->Place(f, surface_->Eval(phi, f).p);
}

BladeLoftFace::InPlane BladeLoftFace::NearestInPlane(const Vec2& q,
                                                     double s) const {
  return NearestInPlane(q, surface_->SpanFrame(s));
}

BladeLoftFace::InPlane BladeLoftFace::NearestInPlane(
    const Vec2& q, const BladeSurface::Frame& frame) const {
  const BladeSurface& S = *surface_;
  // Coarse samples; Newton from the three best discrete local minima.
  constexpr int n = K / kStride + 1;
  Vec2 samples[n];
  S.KnotPoints(frame, kStride, samples);
  double d2[n];
  double spacing = 0.0;  // longest chord between neighbouring samples
  Vec2 prev = Vec2::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec2& x = samples[i];
    d2[i] = (x - q).squaredNorm();
    if (i > 0) spacing = std::max(spacing, (x - prev).squaredNorm());
    prev = x;
  }
  spacing = std::sqrt(spacing);
  int best[3] = {-1, -1, -1};
  for (int i = 0; i < n; ++i) {
    const bool local =
        (i == 0 || d2[i] <= d2[i - 1]) && (i == n - 1 || d2[i] <= d2[i + 1]);
    if (!local) continue;
    for (int r = 0; r < 3; ++r) {
      if (best[r] < 0 || d2[i] < d2[best[r]]) {
        for (int t = 2; t > r; --t) best[t] = best[t - 1];
        best[r] = i;
        break;
      }
    }
  }
  InPlane out;
  out.dist = kInf;
  const double h = kTwoPi / K;
  auto consider = [&](Kind kind, double t, double d) {
    if (d < out.dist) out = InPlane{kind, t, d};
  };
  for (int r = 0; r < 3 && best[r] >= 0; ++r) {
    // A bracket's curve lies within `spacing` of its samples, so it cannot
    // beat the best sample by more than that.
    if (r > 0 && std::sqrt(d2[best[r]]) - spacing > std::sqrt(d2[best[0]])) {
      continue;
    }
    // Minimise e(phi) = |P - q|^2 on the bracket round the sample.
    double lo = std::max(0.0, (best[r] - 1) * kStride * h);
    double hi = std::min(kTwoPi, (best[r] + 1) * kStride * h);
    auto de = [&](double phi, double* dde) {
      const BladeSurface::Curve sec = S.EvalCurve(phi, frame);
      const Vec2 r2 = sec.p - q;
      *dde = sec.p_f.squaredNorm() + r2.dot(sec.p_ff);
      return r2.dot(sec.p_f);
    };
    // e' at the bracket's ends; at a clamped corner e' = 0 there, and its
    // sign just inside is that of +-(p - q) . p_phi_phi.
    auto end_slope = [&](double phi) {
      const BladeSurface::Curve sec = S.EvalCurve(phi, frame);
      const Vec2 r2 = sec.p - q;
      if ((phi == 0.0 || phi == kTwoPi) && ClampedCorner(sec.p_f, sec.p_ff)) {
        return (phi == 0.0 ? 1.0 : -1.0) * r2.dot(sec.p_ff);
      }
      return r2.dot(sec.p_f);
    };
    double dd;
    const double g_lo = end_slope(lo), g_hi = end_slope(hi);
    double phi;
    if (g_lo >= 0.0 && g_hi <= 0.0) {  // two endpoint minima: take both
      for (double e : {lo, hi}) {
        consider(Kind::kSide, e, (S.EvalCurve(e, frame).p - q).norm());
      }
      continue;
    }
    if (g_lo >= 0.0) {
      phi = lo;
    } else if (g_hi <= 0.0) {
      phi = hi;
    } else {
      // Root of e' in (lo, hi): Newton from the sample, safeguarded by
      // bisection.
      phi = best[r] * kStride * h;
      if (!(phi > lo && phi < hi)) phi = 0.5 * (lo + hi);
      for (int it = 0; it < 100; ++it) {
        const double g = de(phi, &dd);
        if (g == 0.0) break;
        (g < 0.0 ? lo : hi) = phi;
        double next = dd > 0.0 ? phi - g / dd : 0.5 * (lo + hi);
        if (!(next > lo && next < hi)) {
          // A Newton step within round-off that lands on the bracket end phi
          // has just become: phi is the root, which bisection would only
          // creep back to.
          if (dd > 0.0 && std::abs(next - phi) <= 1e-15 * kTwoPi) break;
          next = 0.5 * (lo + hi);
        }
        const bool done =
            std::abs(next - phi) <= 1e-15 * kTwoPi || hi - lo <= 1e-15 * kTwoPi;
        phi = next;
        if (done) break;
      }
    }
    consider(Kind::kSide, phi, (S.EvalCurve(phi, frame).p - q).norm());
  }
  // The trailing-edge segment from the pressure corner B to the suction
  // corner A, and the corners themselves.
  const Vec2 a = samples[0], b = samples[n - 1];  // knots 0 and K
  const Vec2 d = a - b;
  const double l2 = d.squaredNorm();
  const bool blunt = l2 > 1e-24 * S.max_chord() * S.max_chord();
  if (blunt) {
    const double tau = (q - b).dot(d) / l2;
    if (tau > 0.0 && tau < 1.0) {
      consider(Kind::kSegment, tau, (b + tau * d - q).norm());
    }
  }
  // A hit on a corner is the corner's: always where the edge is blunt, and
  // at a sharp edge where the spline is clamped (p_phi = 0, no side normal).
  if (out.kind == Kind::kSide && (out.t == 0.0 || out.t == kTwoPi)) {
    const BladeSurface::Curve c = S.EvalCurve(out.t, frame);
    if (blunt || ClampedCorner(c.p_f, c.p_ff)) {
      out.kind = out.t == 0.0 ? Kind::kCornerSuction : Kind::kCornerPressure;
    }
  }
  return out;
}

BladeLoftFace::PlaneJet BladeLoftFace::ComputeInPlane(
    const Vec2& q, const BladeSurface::Frame& frame, const InPlane& hit) const {
  const BladeSurface& S = *surface_;
  const double o = S.orientation();
  // F, dF/dq, dF/ds and the (q, s) Hessian.
  double f = 0.0, f_s = 0.0, f_ss = 0.0;
  Vec2 f_q = Vec2::Zero(), f_qs = Vec2::Zero();
  Mat2 f_qq = Mat2::Zero();
  if (hit.kind == Kind::kSide) {
    const BladeSurface::Section c = S.Eval(hit.t, frame);
    const double speed = c.p_f.norm();
    const Vec2 t = c.p_f / speed;
    const Vec2 n = Inward(o, t);
    const Vec2 n_f = Inward(o, UnitDerivative(t, speed, c.p_ff));
    const Vec2 n_s = Inward(o, UnitDerivative(t, speed, c.p_fs));
    const Vec2 r = c.p - q;
    const double h_f = c.p_f.squaredNorm() + r.dot(c.p_ff);
    const double h_s = c.p_s.dot(c.p_f) + r.dot(c.p_fs);
    const Vec2 phi_q = c.p_f / h_f;
    const double phi_s = -h_s / h_f;
    f = n.dot(q - c.p);
    f_q = n;
    f_s = -n.dot(c.p_s);
    f_qq = n_f * phi_q.transpose();
    const double k = n_f.dot(c.p_s) + n.dot(c.p_fs);
    // d(f_q)/ds and d(f_s)/dq agree; average for symmetry in round-off.
    f_qs = 0.5 * ((n_f * phi_s + n_s) - k * phi_q);
    f_ss = -k * phi_s - n_s.dot(c.p_s) - n.dot(c.p_ss);
  } else {
    const BladeSurface::Section ca = S.Eval(0.0, frame);
    const BladeSurface::Section cb = S.Eval(kTwoPi, frame);
    if (hit.kind == Kind::kSegment) {
      const Vec2 d = ca.p - cb.p, d_s = ca.p_s - cb.p_s,
                 d_ss = ca.p_ss - cb.p_ss;
      const double l = d.norm();
      const Vec2 u = d / l;
      const double l_s = u.dot(d_s);
      const Vec2 u_s = (d_s - u * l_s) / l;
      const double l_ss = u_s.dot(d_s) + u.dot(d_ss);
      const Vec2 u_ss = (d_ss - 2.0 * u_s * l_s - u * l_ss) / l;
      const Vec2 n = Inward(o, u), n_s = Inward(o, u_s), n_ss = Inward(o, u_ss);
      const Vec2 r = q - cb.p;
      f = n.dot(r);
      f_q = n;
      f_s = n_s.dot(r) - n.dot(cb.p_s);
      f_qs = n_s;
      f_ss = n_ss.dot(r) - 2.0 * n_s.dot(cb.p_s) - n.dot(cb.p_ss);
    } else {
      const BladeSurface::Section& c =
          hit.kind == Kind::kCornerSuction ? ca : cb;
      const Vec2 r = q - c.p;
      const double d = r.norm();
      // A convex corner: outside unless q is on the inner side of both the
      // side's and the segment's normals (at a sharp edge, of both sides').
      const bool at_end = hit.kind == Kind::kCornerPressure;
      const Vec2 tn = Inward(o, CornerTangent(c.p_f, c.p_ff, at_end));
      const Vec2 seg = ca.p - cb.p;
      const Vec2 sn =
          seg.squaredNorm() > 1e-24 * S.max_chord() * S.max_chord()
              ? Inward(o, seg.normalized())
              : Inward(o, at_end ? CornerTangent(ca.p_f, ca.p_ff, false)
                                 : CornerTangent(cb.p_f, cb.p_ff, true));
      const double sign = (r.dot(tn) > 0.0 && r.dot(sn) > 0.0) ? 1.0 : -1.0;
      if (d > 0.0) {
        const Vec2 e = r / d;
        const Mat2 proj = (Mat2::Identity() - e * e.transpose()) / d;
        f = sign * d;
        f_q = sign * e;
        f_s = -sign * e.dot(c.p_s);
        f_qq = sign * proj;
        f_qs = -sign * proj * c.p_s;
        f_ss = sign * (c.p_s.dot(proj * c.p_s) - e.dot(c.p_ss));
      } else {
        f_q = -tn;  // on the corner: any normal of the cone; the side's
        f_s = tn.dot(c.p_s);
      }
    }
  }
  return PlaneJet{f, f_s, f_ss, f_q, f_qs, f_qq};
}

BladeLoftFace::Jet BladeLoftFace::Compute(const Vec3& p) const {
  const BladeSurface& S = *surface_;
  if (S.tilted()) return ComputeTilted(p);
  // Sections in planes z = z(s): chained through s(z).
  const double s = S.SpanAt(p.z());
  const Sample1d z = S.Z(s);
  const double s1 = 1.0 / z.d1, s2 = -z.d2 / (z.d1 * z.d1 * z.d1);
  const BladeSurface::Frame frame = S.SpanFrame(s);
  const Vec2 q(p.x(), p.y());
  Jet jet;
  jet.span = s;
  jet.hit = NearestInPlane(q, frame);
  const PlaneJet d = ComputeInPlane(q, frame, jet.hit);
  jet.f = d.f;
  jet.g << d.f_q, d.f_s * s1;
  jet.h.topLeftCorner<2, 2>() = 0.5 * (d.f_qq + d.f_qq.transpose());
  jet.h.block<2, 1>(0, 2) = d.f_qs * s1;
  jet.h.block<1, 2>(2, 0) = (d.f_qs * s1).transpose();
  jet.h(2, 2) = d.f_ss * s1 * s1 + d.f_s * s2;
  return jet;
}

BladeLoftFace::Jet BladeLoftFace::ComputeTilted(const Vec3& p) const {
  // F(p) = d(u(p), s(p)): s(p) the root of g = n(s) . (p - r(s)), u the
  // in-plane coordinates m_i(s) . (p - r(s)) (m_i the columns of M). The
  // derivatives of s by implicit differentiation of g = 0, those of u and
  // F by the chain rule.
  const BladeSurface& S = *surface_;
  const double s = S.SectionSpan(p);
  const BladeSurface::Frame frame = S.SpanFrame(s);
  const BladeSurface::Plane& pl = frame.plane;
  const Vec3 e = p - pl.r;
  const Vec3 n = pl.m.col(2), n_s = pl.m_s.col(2), n_ss = pl.m_ss.col(2);
  const double g_s = n_s.dot(e) - n.dot(pl.r_s);
  const double g_ss = n_ss.dot(e) - 2.0 * n_s.dot(pl.r_s) - n.dot(pl.r_ss);
  const Vec3 sp = -n / g_s;  // ds/dp
  const Mat3 spp = -(g_ss * sp * sp.transpose() + n_s * sp.transpose() +
                     sp * n_s.transpose()) /
                   g_s;
  Mat3 jac;  // rows du_0/dp, du_1/dp, ds/dp
  Mat3 u_pp[2];
  Vec2 u;
  for (int i = 0; i < 2; ++i) {
    const Vec3 m = pl.m.col(i), m_s = pl.m_s.col(i), m_ss = pl.m_ss.col(i);
    u[i] = m.dot(e);
    const double a = m_s.dot(e) - m.dot(pl.r_s);  // du_i/ds at fixed p
    const double b = m_ss.dot(e) - 2.0 * m_s.dot(pl.r_s) - m.dot(pl.r_ss);
    jac.row(i) = (m + a * sp).transpose();
    u_pp[i] = m_s * sp.transpose() + sp * m_s.transpose() +
              b * sp * sp.transpose() + a * spp;
  }
  jac.row(2) = sp.transpose();
  Jet jet;
  jet.span = s;
  jet.hit = NearestInPlane(u, frame);
  const PlaneJet d = ComputeInPlane(u, frame, jet.hit);
  Mat3 hd;
  hd.topLeftCorner<2, 2>() = 0.5 * (d.f_qq + d.f_qq.transpose());
  hd.block<2, 1>(0, 2) = d.f_qs;
  hd.block<1, 2>(2, 0) = d.f_qs.transpose();
  hd(2, 2) = d.f_ss;
  const Vec3 gd(d.f_q.x(), d.f_q.y(), d.f_s);
  jet.f = d.f;
  jet.g = jac.transpose() * gd;
  const Mat3 h = jac.transpose() * hd * jac + d.f_q.x() * u_pp[0] +
                 d.f_q.y() * u_pp[1] + d.f_s * spp;
  jet.h = 0.5 * (h + h.transpose());
  return jet;
}

namespace {

// Solvers ask for F at every waypoint, then for the gradients and Hessians
// at the same points: keep the jets of many recent points in a direct-mapped
// table (per thread, so concurrent solves stay independent), keyed by the
// face and the point's bits.
template <typename Jet>
struct JetEntry {
  unsigned long long face = 0;  // no face has id 0
  Vec3 p = Vec3::Zero();
  Jet jet;
};

template <typename Jet>
JetEntry<Jet>& JetSlot(unsigned long long id, const Vec3& p) {
  constexpr int kBits = 12;
  thread_local std::vector<JetEntry<Jet>> table;
  if (table.empty()) table.resize(std::size_t{1} << kBits);
  std::uint64_t h = id * 0x9e3779b97f4a7c15ULL;
  for (int i = 0; i < 3; ++i) {
    const double c = p[i] + 0.0;  // -0 and +0 compare equal: one slot
    std::uint64_t bits;
    std::memcpy(&bits, &c, sizeof bits);
    h = (h ^ bits) * 0xff51afd7ed558ccdULL;
    h ^= h >> 33;
  }
  return table[h >> (64 - kBits)];
}

}  // namespace

const BladeLoftFace::Jet& BladeLoftFace::Evaluate(const Vec3& p) const {
  JetEntry<Jet>& e = JetSlot<Jet>(id_, p);
  if (e.face != id_ || e.p != p) {
    e.jet = Compute(p);
    e.face = id_;
    e.p = p;
  }
  return e.jet;
}

const BladeLoftFace::Jet* BladeLoftFace::Cached(const Vec3& p) const {
  const JetEntry<Jet>& e = JetSlot<Jet>(id_, p);
  return e.face == id_ && e.p == p ? &e.jet : nullptr;
}

double BladeLoftFace::Value(const Vec3& p) const { return Evaluate(p).f; }
Vec3 BladeLoftFace::Gradient(const Vec3& p) const { return Evaluate(p).g; }
Mat3 BladeLoftFace::Hessian(const Vec3& p) const { return Evaluate(p).h; }

}  // namespace bladepath
