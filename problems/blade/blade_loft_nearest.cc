// The loft's nearest surface point: box-bounded Newton on the side patch
// (phi, s) or the trailing-edge strip (tau, s), from the in-plane nearest
// point of the section through p and from a coarse grid of surface points.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "problems/blade/blade_loft.h"

namespace bladepath {
namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kInf = std::numeric_limits<double>::infinity();

// A patch point and its derivatives in the patch parameters (a, s).
struct Patch {
  Vec3 x, x_a, x_s, x_aa, x_as, x_ss;
};

Vec3 Lift2(const Vec2& v) { return Vec3(v.x(), v.y(), 0.0); }

// The in-plane patch point (a in place of phi) placed in the blade frame:
// r + M (q, 0) and its derivatives.
Patch Lift(const BladeSurface& S, const BladeSurface::Frame& f,
           const BladeSurface::Section& c) {
  Patch pt;
  if (!S.tilted()) {
    const Sample1d& z = f.ref_z;
    pt.x << c.p, z.v;
    pt.x_a << c.p_f, 0.0;
    pt.x_s << c.p_s, z.d1;
    pt.x_aa << c.p_ff, 0.0;
    pt.x_as << c.p_fs, 0.0;
    pt.x_ss << c.p_ss, z.d2;
    return pt;
  }
  const BladeSurface::Plane& pl = f.plane;
  const Vec3 q = Lift2(c.p), q_a = Lift2(c.p_f), q_s = Lift2(c.p_s);
  pt.x = pl.r + pl.m * q;
  pt.x_a = pl.m * q_a;
  pt.x_s = pl.r_s + pl.m_s * q + pl.m * q_s;
  pt.x_aa = pl.m * Lift2(c.p_ff);
  pt.x_as = pl.m_s * q_a + pl.m * Lift2(c.p_fs);
  pt.x_ss = pl.r_ss + pl.m_ss * q + 2.0 * (pl.m_s * q_s) + pl.m * Lift2(c.p_ss);
  return pt;
}

}  // namespace

BladeLoftFace::Candidate BladeLoftFace::Minimise(const Vec3& p,
                                                 Candidate c) const {
  const BladeSurface& S = *surface_;
  auto eval = [&](double a, double s) {
    const BladeSurface::Frame frame = S.SpanFrame(s);
    // The in-plane patch point, a for phi.
    return Lift(S, frame, c.strip ? S.EvalSegment(a, frame) : S.Eval(a, frame));
  };
  const Vec2 lo(0.0, S.s_min());
  const Vec2 hi(c.strip ? 1.0 : kTwoPi, S.s_max());
  Vec2 x(std::clamp(c.a, lo[0], hi[0]), std::clamp(c.s, lo[1], hi[1]));
  Patch pt = eval(x[0], x[1]);
  double e = (pt.x - p).squaredNorm();
  for (int it = 0; it < 100; ++it) {
    const Vec3 r = pt.x - p;
    const Vec2 g(2.0 * pt.x_a.dot(r), 2.0 * pt.x_s.dot(r));
    Mat2 jtj;
    jtj << pt.x_a.squaredNorm(), pt.x_a.dot(pt.x_s), pt.x_a.dot(pt.x_s),
        pt.x_s.squaredNorm();
    Mat2 hess = 2.0 * jtj;
    hess(0, 0) += 2.0 * r.dot(pt.x_aa);
    hess(0, 1) += 2.0 * r.dot(pt.x_as);
    hess(1, 0) += 2.0 * r.dot(pt.x_as);
    hess(1, 1) += 2.0 * r.dot(pt.x_ss);
    // Variables held at a bound the gradient pushes against.
    bool fixed[2];
    for (int i = 0; i < 2; ++i) {
      fixed[i] = (x[i] <= lo[i] && g[i] > 0.0) || (x[i] >= hi[i] && g[i] < 0.0);
    }
    Vec2 step = Vec2::Zero();
    auto solve = [&](const Mat2& m) {
      Vec2 st = Vec2::Zero();
      if (!fixed[0] && !fixed[1]) {
        Eigen::LDLT<Mat2> ldlt(m);
        if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
        st = -ldlt.solve(g);
      } else {
        for (int i = 0; i < 2; ++i) {
          if (fixed[i]) continue;
          if (!(m(i, i) > 0.0)) return false;
          st[i] = -g[i] / m(i, i);
        }
      }
      if (!st.allFinite()) return false;
      step = st;
      return true;
    };
    const bool convex = hess.determinant() > 0.0 && hess(0, 0) > 0.0;
    if (!((convex || fixed[0] || fixed[1]) && solve(hess))) {
      // Gauss-Newton, damped: always a descent direction.
      const double lambda = 1e-12 * (jtj.trace() + 1e-300);
      if (!solve(2.0 * jtj + lambda * Mat2::Identity())) break;
    }
    // Backtrack on e within the box.
    double t = 1.0;
    Vec2 next;
    Patch next_pt;
    double next_e = kInf;
    for (int ls = 0; ls < 40; ++ls, t *= 0.5) {
      next = (x + t * step).cwiseMax(lo).cwiseMin(hi);
      next_pt = eval(next[0], next[1]);
      next_e = (next_pt.x - p).squaredNorm();
      if (next_e <= e) break;
    }
    if (!(next_e <= e)) break;
    const double moved = (next_pt.x - pt.x).norm();
    x = next;
    pt = next_pt;
    e = next_e;
    if (moved <= 1e-15 * (1.0 + p.norm())) break;
  }
  c.a = x[0];
  c.s = x[1];
  c.dist2 = e;
  return c;
}

std::vector<BladeLoftFace::Candidate> BladeLoftFace::Starts(
    const Vec3& p) const {
  const BladeSurface& S = *surface_;
  std::vector<Candidate> starts;
  double best = kInf;
  // The in-plane nearest point of the section through p (clamped to the
  // surface's span) is on the surface, so it bounds the distance. Where F
  // was just evaluated at p within the span (a point tested for inside
  // before its nearest point is sought), its jet holds both.
  double sp;
  InPlane hit;
  const Jet* jet = Cached(p);
  if (jet != nullptr && jet->span >= S.s_min() && jet->span <= S.s_max()) {
    sp = jet->span;
    hit = jet->hit;
  } else {
    sp = std::clamp(S.SectionSpan(p), S.s_min(), S.s_max());
    const BladeSurface::Frame frame = S.SpanFrame(sp);
    hit = NearestInPlane(S.InPlane(frame, p), frame);
  }
  const bool strip = hit.kind == Kind::kSegment;
  Candidate c{strip, hit.t, sp, 0.0};
  if (hit.kind == Kind::kCornerSuction) c.a = 0.0;
  if (hit.kind == Kind::kCornerPressure) c.a = kTwoPi;
  best = (CandidatePoint(c) - p).norm();
  starts.push_back(c);
  const bool corner =
      hit.kind == Kind::kCornerSuction || hit.kind == Kind::kCornerPressure;
  // The trailing-edge strip next to a corner, unless the edge is sharp.
  if (corner) {
    const BladeSurface::Frame frame = S.SpanFrame(sp);
    if ((S.Eval(0.0, frame).p - S.Eval(kTwoPi, frame).p).norm() >
        1e-12 * S.max_chord()) {
      starts.push_back(
          {true, hit.kind == Kind::kCornerSuction ? 1.0 : 0.0, sp});
    }
  }
  // Coarse grid: only stations within the bound in z can be nearer.
  const int J = BladeSurface::kStations;
  int best_index = -1;
  double best2 = best * best;
  for (int j = 0; j < J; ++j) {
    if (grid_z_[j].second < p.z() - best || grid_z_[j].first > p.z() + best) {
      continue;
    }
    for (int i = 0; i < kGridPerStation; ++i) {
      const int idx = j * kGridPerStation + i;
      const double d2 = (grid_[idx] - p).squaredNorm();
      if (d2 < best2) {
        best2 = d2;
        best_index = idx;
      }
    }
  }
  if (best_index >= 0) {
    const int j = best_index / kGridPerStation,
              i = best_index % kGridPerStation;
    const double s = double(j) / (J - 1);
    if (i < kGridSide) {
      starts.push_back({false, BladeSurface::KnotPhi(2 * i), s});
    } else {
      starts.push_back({true, 0.25 * (i - kGridSide + 1), s});
    }
  }
  return starts;
}

Vec3 BladeLoftFace::CandidatePoint(const Candidate& c) const {
  if (!c.strip) return SurfacePoint(c.a, c.s);
  const BladeSurface::Frame f = surface_->SpanFrame(c.s);
  return surface_->Place(f, surface_->EvalSegment(c.a, f).p);
}

bool BladeLoftFace::NearestSurfacePoint(const Vec3& p, Vec3* nearest) const {
  Candidate best;
  best.dist2 = kInf;
  for (const Candidate& start : Starts(p)) {
    const Candidate c = Minimise(p, start);
    if (c.dist2 < best.dist2) best = c;
  }
  if (!std::isfinite(best.dist2)) return false;
  *nearest = CandidatePoint(best);
  return true;
}

std::vector<Vec3> BladeLoftFace::SurfaceStationaryPoints(const Vec3& p) const {
  std::vector<Vec3> points;
  Vec3 nearest;
  if (NearestSurfacePoint(p, &nearest)) points.push_back(nearest);
  // Local minima from the in-plane nearest points of the end sections.
  for (double s : {surface_->s_min(), surface_->s_max()}) {
    const BladeSurface::Frame f = surface_->SpanFrame(s);
    const InPlane hit = NearestInPlane(surface_->InPlane(f, p), f);
    Candidate c{hit.kind == Kind::kSegment, hit.t, s, 0.0};
    if (hit.kind == Kind::kCornerPressure) c.a = kTwoPi;
    if (hit.kind == Kind::kCornerSuction) c.a = 0.0;
    const Vec3 x = CandidatePoint(Minimise(p, c));
    bool known = false;
    for (const Vec3& y : points) known = known || (y - x).norm() < 1e-9;
    if (!known) points.push_back(x);
  }
  return points;
}

}  // namespace bladepath
