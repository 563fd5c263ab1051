#include "problems/certify/inscribed_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "problems/certify/rounding.h"

namespace bladepath::certify {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A closed interval with outward rounding: every operation's exact result
// for any reals in its operands lies in the computed interval.
struct Iv {
  double lo, hi;
  explicit Iv(double v) : lo(v), hi(v) {}
  Iv(double l, double h) : lo(l), hi(h) {}
};
Iv Out(double l, double h) { return Iv(BelowRounded(l), AboveRounded(h)); }
Iv operator+(Iv a, Iv b) { return Out(a.lo + b.lo, a.hi + b.hi); }
Iv operator-(Iv a, Iv b) { return Out(a.lo - b.hi, a.hi - b.lo); }
Iv operator*(Iv a, Iv b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return Out(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
}
// Denominator of one sign, not containing 0.
Iv operator/(Iv a, Iv b) {
  const double p[4] = {a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi};
  return Out(*std::min_element(p, p + 4), *std::max_element(p, p + 4));
}
// The exact range of t^2 (no dependency loss).
Iv Sqr(Iv a) {
  const double l = std::abs(a.lo), h = std::abs(a.hi);
  const double top = std::max(l, h) * std::max(l, h);
  const double bottom = a.lo <= 0.0 && a.hi >= 0.0 ? 0.0 : std::min(l, h);
  return Out(bottom * bottom, top);
}

// Upper bound of a t^2 + b t over [lo, hi] for a <= 0: a concave function
// is largest at an end where its derivative keeps one sign over the
// interval, and never above its vertex value -b^2 / (4a).
double ConcaveMax(double a, double b, Iv t) {
  const auto at = [&](double x) {
    return (Iv(a) * Sqr(Iv(x)) + Iv(b) * Iv(x)).hi;
  };
  const Iv slope = Iv(2.0 * a) * t + Iv(b);  // 2a exact
  if (slope.hi <= 0.0) return at(t.lo);
  if (slope.lo >= 0.0) return at(t.hi);
  if (a == 0.0) return std::max(at(t.lo), at(t.hi));
  return (Iv(0.0) - Sqr(Iv(b)) / (Iv(4.0) * Iv(a))).hi;
}

// p == a * b exactly, with no gradual underflow (so the FMA residual is
// exact and is 0 only for an exact product).
bool ExactProduct(double a, double b, double p) {
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(p)) {
    return false;
  }
  if (p == 0.0) return a == 0.0 || b == 0.0;
  return std::abs(p) >= 0x1p-900 && std::fma(a, b, -p) == 0.0;
}

bool IsPlane(const QuadricCoefficients& q) { return q.A.isZero(0.0); }

bool Same(const QuadricCoefficients& p, const QuadricCoefficients& q) {
  return p.A == q.A && p.b == q.b && p.c == q.c;
}

// Condition 1 for one face; false with the reason.
bool Homogeneous(const QuadricCoefficients& q, double h, std::string* why) {
  const Mat3& A = q.A;
  if (A != A.transpose()) {
    *why = "not symmetric";
    return false;
  }
  if (IsPlane(q)) {
    // b.(x, y, h - w) + c is degree 1 in (x, y, w) iff b_z h + c = 0.
    if (!ExactProduct(q.b[2], h, -q.c)) {
      *why = "a plane not through the apex";
      return false;
    }
    return true;
  }
  if (A(0, 1) != 0.0 || !(A(0, 0) <= 0.0) || !(A(1, 1) <= 0.0)) {
    *why = "not concave and separable at w = 1";
    return false;
  }
  // Degree 0 and 1 parts vanish: b = -2 h A_.z, c = A_zz h^2.
  double t = 0.0;
  for (int i = 0; i < 3; ++i) {
    t = A(i, 2) * h;
    if (!ExactProduct(A(i, 2), h, t) || q.b[i] != -2.0 * t) {
      *why = "linear terms not those of a cone through the apex";
      return false;
    }
  }
  if (!ExactProduct(t, h, q.c)) {  // t = A_zz h
    *why = "constant not that of a cone through the apex";
    return false;
  }
  return true;
}

// Upper bound of a section face at w = 1 over the box u x v.
double FaceMax(const QuadricCoefficients& q, Iv u, Iv v) {
  if (IsPlane(q)) {
    // b_x u + b_y v - b_z.
    return (Iv(q.b[0]) * u + Iv(q.b[1]) * v - Iv(q.b[2])).hi;
  }
  // A_xx u^2 - 2 A_xz u + A_yy v^2 - 2 A_yz v + A_zz: separable.
  const double x = ConcaveMax(q.A(0, 0), -2.0 * q.A(0, 2), u);
  const double y = ConcaveMax(q.A(1, 1), -2.0 * q.A(1, 2), v);
  return (Iv(x) + Iv(y) + Iv(q.A(2, 2))).hi;
}

// Value at w = 1 at the origin, exact: A_zz or -b_z.
double FaceAtOrigin(const QuadricCoefficients& q) {
  return IsPlane(q) ? -q.b[2] : q.A(2, 2);
}

// Condition 2: alpha u^2 + beta v^2 < T on U; false with the reason.
bool SectionInside(const std::vector<QuadricCoefficients>& section,
                   double alpha, double beta, double level, long max_boxes,
                   std::string* why) {
  for (const QuadricCoefficients& q : section) {
    if (!(FaceAtOrigin(q) > 0.0)) {
      *why = "the section region does not contain the axis";
      return false;
    }
  }
  // alpha U^2 >= T and beta V^2 >= T on the box's sides.
  const double bu = AboveRounded(std::sqrt(AboveRounded(level / alpha)));
  const double bv = AboveRounded(std::sqrt(AboveRounded(level / beta)));
  struct Box {
    Iv u, v;
  };
  std::vector<Box> stack = {{Iv(-bu, bu), Iv(-bv, bv)}};
  long boxes = 0;
  while (!stack.empty()) {
    const Box b = stack.back();
    stack.pop_back();
    if (++boxes > max_boxes) {
      *why = "the containment subdivision exceeded its box limit";
      return false;
    }
    bool outside = false;
    for (const QuadricCoefficients& q : section) {
      if (FaceMax(q, b.u, b.v) <= 0.0) {
        outside = true;  // no point with every face > 0
        break;
      }
    }
    if (outside) continue;
    if ((Iv(alpha) * Sqr(b.u) + Iv(beta) * Sqr(b.v)).hi < level) continue;
    const double wu = b.u.hi - b.u.lo, wv = b.v.hi - b.v.lo;
    // Widths below 1e-15 of the box mean the region touches the level set.
    if (std::max(wu, wv) < 1e-15 * std::max(bu, bv)) {
      *why = "the section region reaches the cone's section";
      return false;
    }
    if (wu >= wv) {
      const double m = 0.5 * (b.u.lo + b.u.hi);
      stack.push_back({Iv(b.u.lo, m), b.v});
      stack.push_back({Iv(m, b.u.hi), b.v});
    } else {
      const double m = 0.5 * (b.v.lo + b.v.hi);
      stack.push_back({b.u, Iv(b.v.lo, m)});
      stack.push_back({b.u, Iv(m, b.v.hi)});
    }
  }
  return true;
}

// Lower bound of p2 z^2 + p1 z + p0 over z (the p's intervals about the
// exact coefficients), splitting z where no rule settles it.
double QuadraticMin(Iv p2, Iv p1, Iv p0, Iv z, int depth) {
  const auto at = [&](double x) {
    return (p2 * Sqr(Iv(x)) + p1 * Iv(x) + p0).lo;
  };
  const Iv slope = Iv(2.0) * p2 * z + p1;
  if (slope.hi <= 0.0) return at(z.hi);
  if (slope.lo >= 0.0) return at(z.lo);
  if (p2.hi <= 0.0) return std::min(at(z.lo), at(z.hi));
  if (p2.lo > 0.0) return (p0 - Sqr(p1) / (Iv(4.0) * p2)).lo;
  if (depth == 0) return -kInf;
  const double m = 0.5 * (z.lo + z.hi);
  return std::min(QuadraticMin(p2, p1, p0, Iv(z.lo, m), depth - 1),
                  QuadraticMin(p2, p1, p0, Iv(m, z.hi), depth - 1));
}

}  // namespace

double SectionLevelMargin(const QuadricCoefficients& side, double level,
                          double apex_z, double z_lo, double z_hi) {
  // q(z) - T (h - z)^2 = (A_zz - T) z^2 + (b_z + 2 T h) z + (c - T h^2).
  const Iv t(level), h(apex_z);
  const Iv p2 = Iv(side.A(2, 2)) - t;
  const Iv p1 = Iv(side.b[2]) + Iv(2.0) * t * h;
  const Iv p0 = Iv(side.c) - t * Sqr(h);
  return QuadraticMin(p2, p1, p0, Iv(z_lo, z_hi), 30);
}

bool CheckInscribed(const std::vector<QuadricCoefficients>& cone,
                    const InscribedSolid& s, std::string* reason,
                    long max_boxes) {
  const auto fail = [&](const std::string& why) {
    *reason = "inscribed solid: " + why;
    return false;
  };
  if (cone.size() != 3) return fail("the solid is not an elliptic cone");
  const QuadricCoefficients &side = cone[0], &bottom = cone[1], &top = cone[2];
  const Mat3& A = side.A;
  const bool side_ok = A(0, 1) == 0.0 && A(0, 2) == 0.0 && A(1, 2) == 0.0 &&
                       A == A.transpose() && A(0, 0) < 0.0 && A(1, 1) < 0.0 &&
                       side.b[0] == 0.0 && side.b[1] == 0.0;
  const bool caps_ok = IsPlane(bottom) && IsPlane(top) &&
                       bottom.b == Vec3(0, 0, 1) && top.b == Vec3(0, 0, -1);
  if (!side_ok || !caps_ok) return fail("the solid is not an elliptic cone");
  const double z_lo = -bottom.c, z_hi = top.c;  // exact
  const double h = s.apex_z;
  const int n = static_cast<int>(s.faces.size());
  if (n < 3 || !Same(s.faces[n - 2], bottom) || !Same(s.faces[n - 1], top)) {
    return fail("its last two faces are not the cone's caps");
  }
  if (!(z_lo < z_hi) || !(h > z_hi) || !std::isfinite(h) || !(s.level > 0.0) ||
      !std::isfinite(s.level)) {
    return fail("apex at or below the top cap, or a bad level");
  }
  const std::vector<QuadricCoefficients> section(s.faces.begin(),
                                                 s.faces.end() - 2);
  for (int m = 0; m < n - 2; ++m) {
    std::string why;
    if (!Homogeneous(section[m], h, &why)) {
      return fail("face " + std::to_string(m) + ": " + why);
    }
  }
  std::string why;
  if (!SectionInside(section, -A(0, 0), -A(1, 1), s.level, max_boxes, &why)) {
    return fail(why);
  }
  if (!(SectionLevelMargin(side, s.level, h, z_lo, z_hi) >= 0.0)) {
    return fail("the level exceeds the cone's section between the caps");
  }
  return true;
}

}  // namespace bladepath::certify
