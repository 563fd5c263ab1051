#include "problems/certify/inscribed_cone.h"

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "problems/solid.h"

namespace bladepath::certify {
namespace {

// x rounded to `bits` significant bits, towards -inf (dir < 0), +inf
// (dir > 0) or to nearest (dir = 0). Scaling by powers of two is exact.
double RoundBits(double x, int bits, int dir) {
  if (x == 0.0 || !std::isfinite(x)) return x;
  int e = 0;
  const double m = std::ldexp(std::frexp(x, &e), bits);
  const double r = dir < 0   ? std::floor(m)
                   : dir > 0 ? std::ceil(m)
                             : std::round(m);
  return std::ldexp(r, e - bits);
}

// The apex has few bits so that c = A_zz h^2 and b = -2 h A_.z are exact
// with 19-bit coefficients (19 + 2 * 17 <= 53).
constexpr int kApexBits = 17;
constexpr int kCoefficientBits = 19;
constexpr int kPlaneBits = 30;  // a chord's constant: 30 + 17 bits
// The section's semi-axes shrink by a relative 5e-7 (1e-6 in the
// quadratic), which leaves the containment check a margin to resolve.
constexpr double kShrink = 1e-6;
// The experiment's (make_lens.py) safety factor on the arcs' radius.
constexpr double kRadiusFactor = 0.999;

// -(u - cu)^2 - (v - cv)^2 + cu^2 + cv^2 + g at w = 1, homogeneous in w
// about the apex h.
QuadricCoefficients HomogeneousDisk(double cu, double cv, double g, double h) {
  QuadricCoefficients f;
  f.A = Vec3(-1, -1, g).asDiagonal();
  f.A(0, 2) = f.A(2, 0) = -cu;
  f.A(1, 2) = f.A(2, 1) = -cv;
  f.b = Vec3(2 * cu * h, 2 * cv * h, -2 * g * h);
  f.c = g * h * h;
  return f;
}

QuadricCoefficients SectionArc(double centre, double g, double h) {
  return HomogeneousDisk(0.0, centre, g, h);
}

// The disk about (cu, cv) through (or just inside) p: -(u - cu)^2 -
// (v - cv)^2 + r^2 at w = 1, homogeneous in w. The centre has 36 bits
// (b = 2 h c exact), A_zz = r^2 - |c|^2 19 bits, rounded down.
QuadricCoefficients SectionDisk(double cu, double cv, const Eigen::Vector2d& p,
                                const Eigen::Vector2d& q, double h) {
  cu = RoundBits(cu, 53 - kApexBits, 0);
  cv = RoundBits(cv, 53 - kApexBits, 0);
  const Eigen::Vector2d c(cu, cv);
  const double r2 = std::min((p - c).squaredNorm(), (q - c).squaredNorm());
  const double g = RoundBits(r2 - c.squaredNorm(), kCoefficientBits, -1);
  return HomogeneousDisk(cu, cv, g, h);
}

// Ends of `arcs` spans over [0, pi] (the upper side's eccentric angle,
// mirrored below) that spread the sagitta of secant arcs of radius
// `radius` (about (kappa - 1/R) L^2 / 8 per span) evenly.
std::vector<double> EvenSagittaEnds(double a, double b, double radius,
                                    int arcs) {
  const auto density = [&](double t) {
    const double speed = std::hypot(a * std::sin(t), b * std::cos(t));
    const double kappa = a * b / (speed * speed * speed);
    return std::sqrt(std::max(kappa - 0.9 / radius, 0.0)) * speed;
  };
  // Ends at even parts of the integral of the density over [0, pi].
  constexpr int kSteps = 4096;
  std::vector<double> cdf(kSteps + 1, 0.0);
  for (int k = 0; k < kSteps; ++k) {
    cdf[k + 1] = cdf[k] + density((k + 0.5) * M_PI / kSteps);
  }
  std::vector<double> ends = {0.0};
  for (int j = 1; j < arcs; ++j) {
    const double target = cdf[kSteps] * j / arcs;
    int k = 0;
    while (cdf[k + 1] < target) ++k;
    ends.push_back((k + (target - cdf[k]) / (cdf[k + 1] - cdf[k])) * M_PI /
                   kSteps);
  }
  ends.push_back(M_PI);
  return ends;
}

// Secant arcs of radius `radius` (at least the ellipse's largest radius of
// curvature, a^2/b) over the spans `ends[side]` of each side: a circle
// that curves less than the ellipse everywhere and passes through two of
// its points lies inside it between them and outside beyond, so each disk
// holds all of the ellipse but its own span's cap.
void SecantArcs(double a, double b, double radius,
                const std::vector<double> (&ends)[2], double h,
                InscribedSolid* s) {
  for (int k : {0, 1}) {
    const int side = k == 0 ? 1 : -1;
    const std::vector<double>& e = ends[k];
    for (size_t j = 0; j + 1 < e.size(); ++j) {
      const Eigen::Vector2d p(a * std::cos(e[j]), side * b * std::sin(e[j]));
      const Eigen::Vector2d q(a * std::cos(e[j + 1]),
                              side * b * std::sin(e[j + 1]));
      const Eigen::Vector2d mid = 0.5 * (p + q);
      const double half = 0.5 * (q - p).norm();
      Eigen::Vector2d inward((q - p).y(), -(q - p).x());
      inward.normalize();
      if (inward.dot(mid) > 0) inward = -inward;
      const Eigen::Vector2d c =
          mid + inward * std::sqrt(radius * radius - half * half);
      s->faces.push_back(SectionDisk(c.x(), c.y(), p, q, h));
      s->names.push_back(std::string(side > 0 ? "upper" : "lower") + "_arc" +
                         std::to_string(j));
    }
  }
}

QuadricCoefficients SectionPlane(double nu, double nv, double cc, double h) {
  // cc - nu u - nv v at w = 1, homogeneous in w.
  QuadricCoefficients q;
  q.b = Vec3(-nu, -nv, -cc);
  q.c = cc * h;
  return q;
}

// The cone's caps, then the containment check.
bool Finish(const std::vector<QuadricCoefficients>& cone, InscribedSolid s,
            InscribedSolid* out, std::string* reason) {
  s.faces.push_back(cone[1]);
  s.faces.push_back(cone[2]);
  s.names.push_back("bottom");
  s.names.push_back("top");
  if (!CheckInscribed(cone, s, reason)) return false;
  *out = std::move(s);
  return true;
}

// The side's double root is its apex; rounded down, the inscribed sections
// shrink relative to the cone's towards the top.
double RoundedApex(const QuadricCoefficients& side) {
  return RoundBits(-side.b[2] / (2 * side.A(2, 2)), kApexBits, -1);
}

}  // namespace

bool InscribedConeApplies(const std::vector<QuadricCoefficients>& cone,
                          std::string* reason) {
  if (cone.size() != 3 || !(cone[0].A(2, 2) > 0.0)) {
    *reason = "not an elliptic cone";
    return false;
  }
  if (!(RoundedApex(cone[0]) > cone[2].c) ||
      !(-cone[0].A(0, 0) < -cone[0].A(1, 1))) {
    *reason = "not a cone thin along y with its apex above the top";
    return false;
  }
  return true;
}

namespace {

// The cone's section at w = 1 that the inscribed faces live in: apex h
// (rounded), the level T proven for it and the semi-axes of
// {alpha u^2 + beta v^2 <= T}, shrunk by kShrink.
struct Section {
  double h = 0.0, level = 0.0, a = 0.0, b = 0.0;
};

bool MakeSection(const std::vector<QuadricCoefficients>& cone, Section* out,
                 std::string* reason) {
  if (!InscribedConeApplies(cone, reason)) return false;
  const QuadricCoefficients& side = cone[0];
  const double alpha = -side.A(0, 0), beta = -side.A(1, 1);
  const double z_lo = -cone[1].c, z_hi = cone[2].c;
  const double h = RoundedApex(side);
  const auto q = [&](double z) {
    return (side.A(2, 2) * z + side.b[2]) * z + side.c;
  };
  double level = (1 - 1e-12) * std::min(q(z_lo) / ((h - z_lo) * (h - z_lo)),
                                        q(z_hi) / ((h - z_hi) * (h - z_hi)));
  for (int k = 0;
       k < 60 && !(SectionLevelMargin(side, level, h, z_lo, z_hi) >= 0.0);
       ++k) {
    level *= 1 - 1e-10 * std::ldexp(1.0, k / 2);
  }
  out->h = h;
  out->level = level;
  out->a = std::sqrt(level * (1 - kShrink) / alpha);
  out->b = std::sqrt(level * (1 - kShrink) / beta);
  return true;
}

// The secant arcs' radius: just above the ellipse's largest radius of
// curvature.
double ArcRadius(const Section& sec) {
  return (1 + 1e-3) * sec.a * sec.a / sec.b;
}

}  // namespace

bool BuildInscribedCone(const std::vector<QuadricCoefficients>& cone,
                        double delta, int arcs, InscribedSolid* out,
                        std::string* reason) {
  if (!(delta >= 0.0)) {
    *reason = "negative cut-off angle";
    return false;
  }
  Section sec;
  if (!MakeSection(cone, &sec, reason)) return false;
  const double a = sec.a, b = sec.b, h = sec.h;
  InscribedSolid s;
  s.apex_z = h;
  s.level = sec.level;
  if (arcs >= 2) {
    const double radius = ArcRadius(sec);
    const std::vector<double> even = EvenSagittaEnds(a, b, radius, arcs);
    SecantArcs(a, b, radius, {even, even}, h, &s);
    return Finish(cone, std::move(s), out, reason);
  }
  const double y_e = b * std::sin(delta);
  // The largest radius whose arc through (0, b) stays inside the ellipse
  // down to |v| = y_e (make_lens.py's docstring), times the safety factor.
  const double radius =
      kRadiusFactor * ((a * a / (b * b)) * (b + y_e) + b - y_e) / 2;
  const double centre = RoundBits(b - radius, kCoefficientBits, 0);
  // Top of the upper arc at (0, b) or just below it (g rounded down).
  const double g = RoundBits(b * (b - 2 * centre), kCoefficientBits, -1);
  s.faces = {SectionArc(centre, g, h), SectionArc(-centre, g, h)};
  s.names = {"upper_arc", "lower_arc"};
  if (delta > 0.0) {
    const double u2 = g - y_e * y_e + 2 * centre * y_e;
    if (!(u2 > 0.0) || !(y_e < b)) {
      *reason = "no arc end at the chords' height";
      return false;
    }
    const double u1 = std::sqrt(u2);
    for (int sx : {1, -1}) {
      for (int sy : {1, -1}) {
        // From the arc's end (sx u1, sy y_e) to the vertex (sx a, 0).
        const double du = sx * (a - u1), dv = -sy * y_e;
        double nu = dv, nv = -du;
        double cc = nu * sx * u1 + nv * sy * y_e;
        if (cc < 0) nu = -nu, nv = -nv, cc = -cc;  // origin side: n.p < cc
        s.faces.push_back(
            SectionPlane(nu, nv, RoundBits(cc, kPlaneBits, -1), h));
        s.names.push_back(std::string("chord") + (sx > 0 ? "+" : "-") +
                          (sy > 0 ? "+" : "-"));
      }
    }
  }
  return Finish(cone, std::move(s), out, reason);
}

namespace {

// The spans of BuildRefinedArcs: `arcs` even-sagitta spans per side, each
// that holds a waypoint of `near` near the section's boundary (its scaled
// radius within kNear of 1), or lies within kPad of one, split into
// `pieces`.
bool RefinedEnds(const std::vector<QuadricCoefficients>& cone, int arcs,
                 const Path& near, int pieces, Section* sec,
                 std::vector<double> (&ends)[2], std::string* reason) {
  if (arcs < 2 || pieces < 1) {
    *reason = "fewer than 2 arcs or 1 piece";
    return false;
  }
  if (!MakeSection(cone, sec, reason)) return false;
  const std::vector<double> even =
      EvenSagittaEnds(sec->a, sec->b, ArcRadius(*sec), arcs);
  constexpr double kNear = 0.05, kPad = 0.02;
  std::vector<bool> marked[2] = {std::vector<bool>(arcs, false),
                                 std::vector<bool>(arcs, false)};
  for (Eigen::Index i = 0; i < near.rows(); ++i) {
    const double w = sec->h - near(i, 2);
    if (!(w > 0.0)) continue;
    const double eu = near(i, 0) / (w * sec->a);
    const double ev = near(i, 1) / (w * sec->b);
    if (!(std::abs(std::hypot(eu, ev) - 1.0) <= kNear)) continue;
    const double t = std::atan2(ev, eu);
    const int k = t >= 0.0 ? 0 : 1;
    for (int j = 0; j < arcs; ++j) {
      if (even[j] - kPad <= std::abs(t) && std::abs(t) <= even[j + 1] + kPad) {
        marked[k][j] = true;
      }
    }
  }
  for (int k : {0, 1}) {
    ends[k] = {0.0};
    for (int j = 0; j < arcs; ++j) {
      const int parts = marked[k][j] ? pieces : 1;
      for (int m = 1; m <= parts; ++m) {
        ends[k].push_back(even[j] + (even[j + 1] - even[j]) * m / parts);
      }
    }
    ends[k].back() = M_PI;
  }
  return true;
}

}  // namespace

int RefinedArcFaces(const std::vector<QuadricCoefficients>& cone, int arcs,
                    const Path& near, int pieces) {
  Section sec;
  std::vector<double> ends[2];
  std::string why;
  if (!RefinedEnds(cone, arcs, near, pieces, &sec, ends, &why)) return -1;
  return static_cast<int>(ends[0].size() + ends[1].size());  // + 2 caps - 2
}

bool BuildRefinedArcs(const std::vector<QuadricCoefficients>& cone, int arcs,
                      const Path& near, int pieces, InscribedSolid* out,
                      std::string* reason) {
  Section sec;
  std::vector<double> ends[2];
  if (!RefinedEnds(cone, arcs, near, pieces, &sec, ends, reason)) {
    return false;
  }
  InscribedSolid s;
  s.apex_z = sec.h;
  s.level = sec.level;
  SecantArcs(sec.a, sec.b, ArcRadius(sec), ends, sec.h, &s);
  return Finish(cone, std::move(s), out, reason);
}

Problem InscribedProblem(const Problem& real, const InscribedSolid& s) {
  std::vector<std::unique_ptr<Face>> faces;
  for (size_t m = 0; m < s.faces.size(); ++m) {
    const std::string name =
        m < s.names.size() ? s.names[m] : "face" + std::to_string(m);
    faces.push_back(std::make_unique<QuadricFace>(name, s.faces[m]));
  }
  nlohmann::json params = {{"type", "quadrics"},
                           {"faces", InscribedToJson(s).at("faces")}};
  Problem p = real;
  p.name = real.name + "-inscribed";
  p.solid = std::make_shared<Solid>("quadrics", std::move(faces),
                                    real.solid->bounding_box(), params);
  p.feasibility = Feasibility::kOutside;
  return p;
}

nlohmann::json InscribedToJson(const InscribedSolid& s) {
  nlohmann::json faces = nlohmann::json::array();
  for (size_t m = 0; m < s.faces.size(); ++m) {
    const QuadricCoefficients& q = s.faces[m];
    nlohmann::json a = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) a.push_back({q.A(r, 0), q.A(r, 1), q.A(r, 2)});
    faces.push_back(
        {{"name", m < s.names.size() ? s.names[m] : "face" + std::to_string(m)},
         {"A", a},
         {"b", {q.b[0], q.b[1], q.b[2]}},
         {"c", q.c}});
  }
  return {{"apex_z", s.apex_z}, {"level", s.level}, {"faces", faces}};
}

InscribedSolid InscribedFromJson(const nlohmann::json& j) {
  const auto number = [](const nlohmann::json& v, const std::string& where) {
    if (!v.is_number()) throw std::runtime_error(where + ": expected a number");
    return v.get<double>();
  };
  InscribedSolid s;
  s.apex_z = number(j.at("apex_z"), "inscribed.apex_z");
  s.level = number(j.at("level"), "inscribed.level");
  const nlohmann::json& faces = j.at("faces");
  if (!faces.is_array()) throw std::runtime_error("inscribed.faces: array");
  for (size_t m = 0; m < faces.size(); ++m) {
    const std::string where = "inscribed.faces[" + std::to_string(m) + "]";
    const nlohmann::json& f = faces[m];
    QuadricCoefficients q;
    const nlohmann::json& a = f.at("A");
    const nlohmann::json& b = f.at("b");
    if (!a.is_array() || a.size() != 3 || !b.is_array() || b.size() != 3) {
      throw std::runtime_error(where + ": A is 3 x 3 and b has 3 numbers");
    }
    for (int r = 0; r < 3; ++r) {
      if (!a[r].is_array() || a[r].size() != 3) {
        throw std::runtime_error(where + ".A: 3 x 3");
      }
      for (int c = 0; c < 3; ++c) q.A(r, c) = number(a[r][c], where + ".A");
      q.b[r] = number(b[r], where + ".b");
    }
    q.c = number(f.at("c"), where + ".c");
    s.faces.push_back(q);
    s.names.push_back(f.value("name", "face" + std::to_string(m)));
  }
  return s;
}

}  // namespace bladepath::certify
