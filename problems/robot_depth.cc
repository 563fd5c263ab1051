#include "problems/robot_depth.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <vector>

namespace bladepath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Penetration at one point, with the surface point attaining it (the point
// itself where it is not inside: it is then outside S), that point's
// residual distance off its face, and, where that face is concave (A
// negative semi-definite: {F > 0} convex, inside the half-space
// grad F(q) . (x - q) > 0), the unit normal of its tangent plane. Outside,
// `radius` is a distance within which no point is inside S (a ball about q
// = p in the complement): the depth is at most |x - q| - radius.
struct Sample {
  double t = 0.0;
  double depth = 0.0;
  Vec3 p = Vec3::Zero();
  Vec3 q = Vec3::Zero();
  double residual = 0.0;
  bool plane = false;
  Vec3 n = Vec3::Zero();
  double radius = 0.0;
};

// The nearest of the faces' surface points to p: its face (-1 if no face
// has one), the point and its distance (infinite if none).
int NearestFacePoint(const Solid& solid, const Vec3& p, Vec3* nearest,
                     double* dist) {
  *dist = kInf;
  int best = -1;
  for (int m = 0; m < solid.num_faces(); ++m) {
    Vec3 q;
    if (!solid.face(m).NearestSurfacePoint(p, &q)) continue;
    const double d = (q - p).norm();
    if (d < *dist) {
      *dist = d;
      *nearest = q;
      best = m;
    }
  }
  return best;
}

Sample Evaluate(const Solid& solid, const std::vector<bool>& concave,
                const Vec3& a, const Vec3& d, double t) {
  Sample s;
  s.t = t;
  s.p = a + t * d;
  s.q = s.p;
  if (!solid.Inside(s.p)) return s;
  const int best = NearestFacePoint(solid, s.p, &s.q, &s.depth);
  if (best < 0) return s;
  const Face& face = solid.face(best);
  const Vec3 g = face.Gradient(s.q);
  const double norm = g.norm();
  s.residual =
      norm > kMinFaceGradient ? std::abs(face.Value(s.q)) / norm : kInf;
  if (concave[best] && norm > kMinFaceGradient) {
    s.plane = true;
    s.n = g / norm;
  }
  return s;
}

// A sample's bound on the depth at t, convex in t: the distance to its
// tangent plane (linear) or to its surface point, less the radius of a ball
// free of S. `clamp` takes the plane's at 0: the quadric path's. Unclamped,
// a bound below 0 bounds nothing by itself, but where it is, p(t) is not
// inside and the depth is 0, so max(0, min(f0, f1)) is still a bound; and
// every f^2 is then a quadratic in t on an interval with the sample at an
// end, so IntervalBound's fit is exact.
double SampleBound(const Sample& s, const Vec3& a, const Vec3& d, double t,
                   bool clamp) {
  const Vec3 p = a + t * d;
  if (s.plane) {
    const double h = s.n.dot(p - s.q);
    return clamp ? std::max(0.0, h) : h;
  }
  return (p - s.q).norm() - s.radius;
}

// The largest over t in [s0.t, s1.t] of min(f0(t), f1(t)), the two samples'
// bounds, and where it lies.
struct Bound {
  double value;
  double t;
};

Bound IntervalBound(const Vec3& a, const Vec3& d, const Sample& s0,
                    const Sample& s1, bool clamp) {
  const auto f = [&](const Sample& s, double t) {
    return SampleBound(s, a, d, t, clamp);
  };
  const auto both = [&](double t) { return std::min(f(s0, t), f(s1, t)); };
  Bound best = {both(s0.t), s0.t};
  const double m1 = both(s1.t);
  if (m1 > best.value) best = {m1, s1.t};
  // g = f0^2 - f1^2 is a quadratic in t (inside, where the planes' distances
  // are positive): from three values, its roots are where f0 and f1 meet.
  // Between them one of the two is the minimum, convex, largest at an end.
  const auto g = [&](double t) {
    const double f0 = f(s0, t), f1 = f(s1, t);
    return f0 * f0 - f1 * f1;
  };
  const double w = s1.t - s0.t;
  const double g0 = g(s0.t), gm = g(s0.t + 0.5 * w), g1 = g(s1.t);
  // g(s0.t + u w) = c0 + c1 u + c2 u^2.
  const double c0 = g0, c2 = 2.0 * (g0 + g1) - 4.0 * gm, c1 = g1 - g0 - c2;
  double roots[2];
  int count = 0;
  if (std::abs(c2) <= 1e-14 * (std::abs(c1) + std::abs(c0))) {
    if (c1 != 0.0) roots[count++] = -c0 / c1;
  } else {
    const double disc = c1 * c1 - 4.0 * c2 * c0;
    if (disc >= 0.0) {
      const double h = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));
      roots[count++] = h / c2;
      if (h != 0.0) roots[count++] = c0 / h;
    }
  }
  for (int k = 0; k < count; ++k) {
    if (!(roots[k] > 0.0 && roots[k] < 1.0)) continue;
    const double tc = s0.t + roots[k] * w;
    // Round-off in the root: the larger of the two there.
    const double mc = std::max(f(s0, tc), f(s1, tc));
    if (mc > best.value) best = {mc, tc};
  }
  return best;
}

struct Node {
  Sample s0, s1;
  Bound bound;
  bool operator<(const Node& o) const { return bound.value < o.bound.value; }
};

// The parts of [0, 1] where every face is positive along the chord.
std::vector<std::pair<double, double>> InsideIntervals(const Solid& solid,
                                                       const Vec3& a,
                                                       const Vec3& d) {
  std::vector<double> cuts = {0.0, 1.0};
  for (int m = 0; m < solid.num_faces(); ++m) {
    const Face& face = solid.face(m);
    const double qa = d.dot(face.quadric()->A * d);
    const double qb = face.Gradient(a).dot(d);
    const double qc = face.Value(a);
    const auto add = [&](double r) {
      if (r > 0.0 && r < 1.0) cuts.push_back(r);
    };
    if (qa == 0.0) {
      if (qb != 0.0) add(-qc / qb);
      continue;
    }
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0) continue;
    const double h = -0.5 * (qb + std::copysign(std::sqrt(disc), qb));
    add(h / qa);
    if (h != 0.0) add(qc / h);
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<std::pair<double, double>> out;
  for (size_t k = 0; k + 1 < cuts.size(); ++k) {
    if (!(cuts[k + 1] > cuts[k])) continue;
    if (!solid.Inside(a + 0.5 * (cuts[k] + cuts[k + 1]) * d)) continue;
    if (!out.empty() && out.back().second == cuts[k]) {
      out.back().second = cuts[k + 1];
    } else {
      out.push_back({cuts[k], cuts[k + 1]});
    }
  }
  return out;
}

// Face m is a concave quadric: A negative semi-definite.
std::vector<bool> ConcaveFaces(const Solid& solid) {
  std::vector<bool> concave(solid.num_faces(), false);
  for (int m = 0; m < solid.num_faces(); ++m) {
    const QuadricCoefficients* quad = solid.face(m).quadric();
    if (quad == nullptr) continue;
    concave[m] =
        Eigen::SelfAdjointEigenSolver<Mat3>(quad->A, Eigen::EigenvaluesOnly)
            .eigenvalues()
            .maxCoeff() <= 0.0;
  }
  return concave;
}

struct RefineOptions {
  double tolerance = kChordDepthTolerance;
  int max_samples = kChordDepthMaxSamples;
  int first_pieces = 4;  // even pieces of each span first
  bool clamp = true;     // SampleBound's
  double stop_below = -std::numeric_limits<double>::infinity();
  ChordStops* stops = nullptr;  // filled where given
};

// The branch and bound both chord depths share: the spans' first pieces,
// then the interval of largest bound split where it is attained.
template <typename Evaluator>
ChordDepth Refine(const Vec3& a, const Vec3& b,
                  const std::vector<std::pair<double, double>>& spans,
                  const RefineOptions& opt, const Evaluator& evaluate) {
  const Vec3 d = b - a;
  const double roundoff = 1e-15 * (1.0 + a.norm() + b.norm());
  ChordDepth out;
  std::priority_queue<Node> queue;
  double residual = 0.0;  // the largest q residual of a sample kept
  double settled = 0.0;   // bound of intervals too narrow to split
  const auto push = [&](const Sample& s0, const Sample& s1) {
    queue.push({s0, s1, IntervalBound(a, d, s0, s1, opt.clamp)});
  };
  const auto sample = [&](double t) {
    const Sample s = evaluate(t);
    ++out.samples;
    residual = std::max(residual, s.residual);
    if (s.depth > out.lower) {
      out.lower = s.depth;
      out.t = s.t;
    }
    return s;
  };
  if (spans.empty()) return out;  // never inside: 0 exactly
  for (const auto& [lo, hi] : spans) {
    Sample prev = sample(lo);
    for (int k = 1; k <= opt.first_pieces; ++k) {
      const Sample next = sample(lo + (hi - lo) * k / opt.first_pieces);
      push(prev, next);
      prev = next;
    }
  }
  // The depth Refine returns if it stops here.
  const auto depth_now = [&]() {
    const double top =
        std::max(settled, queue.empty() ? 0.0 : queue.top().bound.value);
    return std::max(out.lower, top) + 2.0 * residual + roundoff;
  };
  if (opt.stops != nullptr) {
    opt.stops->ran_with = opt.stop_below;
    opt.stops->stops.clear();
  }
  while (!queue.empty() &&
         queue.top().bound.value > out.lower + opt.tolerance &&
         out.samples < opt.max_samples) {
    if (!(queue.top().bound.value > opt.stop_below)) break;
    if (opt.stops != nullptr) {
      opt.stops->stops.push_back({queue.top().bound.value, depth_now()});
    }
    const Node n = queue.top();
    queue.pop();
    // Split where the bound is attained, kept off the ends so that the
    // widths shrink.
    const double w = n.s1.t - n.s0.t;
    const double tm = std::clamp(n.bound.t, n.s0.t + 0.1 * w, n.s1.t - 0.1 * w);
    if (!(tm > n.s0.t && tm < n.s1.t)) {  // width at round-off: keep it
      settled = std::max(settled, n.bound.value);
      continue;
    }
    const Sample s = sample(tm);
    push(n.s0, s);
    push(s, n.s1);
  }
  const double top =
      std::max(settled, queue.empty() ? 0.0 : queue.top().bound.value);
  out.converged = top <= out.lower + opt.tolerance;
  out.depth = depth_now();
  if (opt.stops != nullptr) opt.stops->final_depth = out.depth;
  return out;
}

// Any face type, any point: inside, as Evaluate (the nearest of the faces'
// surface points, which lie on F = 0 and so outside S). Not inside, q = p
// with the radius of a ball free of S: S lies in {F_m >= 0} for every m,
// so p is at least dist(p, F_m = 0) from S for a face with F_m(p) <= 0,
// the distance to its nearest surface point less twice that point's
// residual. A face's residual is |F(q)| / |grad F(q)| for a quadric (first
// order), |F(q)| otherwise: the loft's F is the distance, in the section
// plane through q, to the section curve there, whose nearest point is a
// surface point.
double Residual(const Face& face, const Vec3& q) {
  const double value = std::abs(face.Value(q));
  if (face.quadric() == nullptr) return value;
  const double norm = face.Gradient(q).norm();
  return norm > kMinFaceGradient ? value / norm : kInf;
}

Sample EvaluateAny(const Solid& solid, const std::vector<bool>& concave,
                   const Vec3& a, const Vec3& d, double t) {
  Sample s;
  s.t = t;
  s.p = a + t * d;
  s.q = s.p;
  if (!solid.Inside(s.p)) {
    for (int m = 0; m < solid.num_faces(); ++m) {
      const Face& face = solid.face(m);
      Vec3 q;
      if (!(face.Value(s.p) <= 0.0) || !face.NearestSurfacePoint(s.p, &q)) {
        continue;
      }
      const double r = (q - s.p).norm() - 2.0 * Residual(face, q);
      if (r > s.radius) s.radius = r;  // NaN-safe: kept at 0
    }
    return s;
  }
  const int best = NearestFacePoint(solid, s.p, &s.q, &s.depth);
  if (best < 0) {  // no surface point: nothing bounds the depth here
    s.depth = 0.0;
    s.residual = kInf;
    return s;
  }
  const Face& face = solid.face(best);
  s.residual = Residual(face, s.q);
  if (concave[best]) {
    const Vec3 g = face.Gradient(s.q);
    const double norm = g.norm();
    if (norm > kMinFaceGradient) {
      s.plane = true;
      s.n = g / norm;
    }
  }
  return s;
}

}  // namespace

bool AllQuadricFaces(const Solid& solid) {
  for (int m = 0; m < solid.num_faces(); ++m) {
    if (solid.face(m).quadric() == nullptr) return false;
  }
  return true;
}

ChordDepth QuadricChordDepth(const Solid& solid, const Vec3& a, const Vec3& b,
                             double stop_below) {
  const Vec3 d = b - a;
  const std::vector<bool> concave = ConcaveFaces(solid);
  RefineOptions opt;
  opt.stop_below = stop_below;
  return Refine(a, b, InsideIntervals(solid, a, d), opt,
                [&](double t) { return Evaluate(solid, concave, a, d, t); });
}

bool ChordStops::DepthAt(double stop_below, double* depth) const {
  if (!(stop_below >= ran_with)) return false;
  for (const auto& [top, d] : stops) {
    if (!(top > stop_below)) {
      *depth = d;
      return true;
    }
  }
  *depth = final_depth;
  return true;
}

ChordDepth BoundedChordDepth(const Solid& solid, const Vec3& a, const Vec3& b,
                             double stop_below, int max_samples,
                             ChordStops* stops) {
  const Vec3 d = b - a;
  const std::vector<bool> concave = ConcaveFaces(solid);
  RefineOptions opt;
  opt.tolerance = kBoundedChordDepthTolerance;
  opt.max_samples = max_samples;
  opt.first_pieces = kBoundedChordDepthFirstPieces;
  opt.clamp = false;
  opt.stop_below = stop_below;
  opt.stops = stops;
  return Refine(a, b, {{0.0, 1.0}}, opt,
                [&](double t) { return EvaluateAny(solid, concave, a, d, t); });
}

}  // namespace bladepath
