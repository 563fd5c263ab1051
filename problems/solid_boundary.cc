// The boundary primitives of Solid that solvers and their searches use:
// signed-distance estimates, nearest boundary points, where a ray leaves the
// solid, projections. They go through the generic Face interface (Value,
// Gradient, Hessian, NearestSurfacePoint); a quadric face only gives the
// ray intersection its closed form.

#include <algorithm>
#include <cmath>
#include <limits>

#include "problems/solid.h"

namespace bladepath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Smallest t > 0 with q(t) = alpha t^2 + beta t + gamma <= 0, given gamma > 0.
double FirstNonPositive(double alpha, double beta, double gamma) {
  const double scale = std::abs(alpha) + std::abs(beta) + std::abs(gamma);
  if (std::abs(alpha) <= 1e-14 * scale) {
    return beta < 0.0 ? -gamma / beta : kInf;
  }
  const double disc = beta * beta - 4.0 * alpha * gamma;
  if (disc < 0.0) return kInf;  // alpha > 0 and q never reaches 0
  // Stable roots: q = -(beta + sign(beta) sqrt(disc)) / 2.
  const double q = -0.5 * (beta + std::copysign(std::sqrt(disc), beta));
  double r1 = q / alpha;
  double r2 = q != 0.0 ? gamma / q : r1;
  if (r1 > r2) std::swap(r1, r2);
  if (r1 > 0.0) return r1;
  if (r2 > 0.0) return r2;
  return kInf;
}

// Faces without a closed form: march, then bisect on Value along the ray.
double FirstNonPositiveMarch(const Face& face, const Vec3& p, const Vec3& u,
                             double reach) {
  const int steps = 256;
  double prev = 0.0;
  for (int s = 1; s <= steps; ++s) {
    const double t = reach * s / steps;
    if (face.Value(p + t * u) <= 0.0) {
      double lo = prev, hi = t;
      for (int k = 0; k < 80; ++k) {
        const double mid = 0.5 * (lo + hi);
        (face.Value(p + mid * u) > 0.0 ? lo : hi) = mid;
      }
      return hi;
    }
    prev = t;
  }
  return kInf;
}

// Moves a boundary point q that rounding left inside S just outside it.
Vec3 NudgeOut(const Solid& solid, Vec3 q, int face) {
  const Vec3 g = solid.face(face).Gradient(q);
  const double gn = g.norm();
  if (gn < kMinFaceGradient) return q;
  double step = 4.0 * std::numeric_limits<double>::epsilon() * (1.0 + q.norm());
  for (int k = 0; k < 40 && solid.Inside(q); ++k, step *= 2.0)
    q -= step * g / gn;
  return q;
}

}  // namespace

double SignedDistanceEstimate(const Face& face, const Vec3& p) {
  const double n = face.Gradient(p).norm();
  return face.Value(p) / std::max(n, kMinFaceGradient);
}

bool Solid::NearestBoundaryPoint(const Vec3& p, Vec3* nearest) const {
  double best = kInf;
  for (int m = 0; m < num_faces(); ++m) {
    Vec3 q;
    if (!face(m).NearestSurfacePoint(p, &q)) continue;
    bool bounds = true;
    for (int b = 0; b < num_faces() && bounds; ++b) {
      if (b == m) continue;
      const Face& f = face(b);
      const double slack = 1e-9 * (1.0 + f.Gradient(q).norm());
      bounds = f.Value(q) >= -slack;
    }
    const double d = (q - p).norm();
    if (bounds && d < best) {
      best = d;
      *nearest = q;
    }
  }
  return best < kInf;
}

double Solid::ExitDistance(const Vec3& p, const Vec3& u) const {
  if (!Inside(p)) return 0.0;
  const double reach = 4.0 * box_.Diagonal();
  double t_exit = kInf;
  for (int m = 0; m < num_faces(); ++m) {
    const Face& f = face(m);
    double t;
    if (const QuadricCoefficients* q = f.quadric()) {
      const double alpha = u.dot(q->A * u);
      const double beta = 2.0 * u.dot(q->A * p) + q->b.dot(u);
      t = FirstNonPositive(alpha, beta, f.Value(p));
    } else {
      t = FirstNonPositiveMarch(f, p, u, reach);
    }
    t_exit = std::min(t_exit, t);
  }
  return t_exit;
}

Vec3 Solid::ProjectOutside(const Vec3& p) const {
  if (!Inside(p)) return p;
  // For a point inside, the nearest point over all face surfaces lies on
  // the boundary of S (the open ball up to it meets no surface).
  double best = kInf;
  Vec3 best_q = p;
  int best_face = 0;
  for (int m = 0; m < num_faces(); ++m) {
    Vec3 q;
    if (!face(m).NearestSurfacePoint(p, &q)) continue;
    const double d = (q - p).norm();
    if (d < best) {
      best = d;
      best_q = q;
      best_face = m;
    }
  }
  return NudgeOut(*this, best_q, best_face);
}

Vec3 Solid::ProjectOntoBoundary(const Vec3& p) const {
  const int m_count = num_faces();
  const double tol = 1e-13 * (1.0 + p.norm());
  auto on_boundary_part = [&](const Vec3& q, int m) {
    for (int b = 0; b < m_count; ++b) {
      if (b != m && SignedDistanceEstimate(face(b), q) < -tol) return false;
    }
    return true;
  };
  double best = kInf;
  Vec3 best_q = p;
  int nearest_face = -1;
  double nearest = kInf;
  Vec3 nearest_q = p;
  for (int m = 0; m < m_count; ++m) {
    Vec3 q;
    if (!face(m).NearestSurfacePoint(p, &q)) continue;
    const double d = (q - p).norm();
    if (d < nearest) {
      nearest = d;
      nearest_q = q;
      nearest_face = m;
    }
    if (d < best && on_boundary_part(q, m)) {
      best = d;
      best_q = q;
    }
  }
  if (best < kInf) return best_q;
  if (nearest_face < 0) return p;
  // The nearest boundary point is on an edge: alternate projections onto
  // the violated faces converge to it for transversal faces.
  Vec3 q = nearest_q;
  int current = nearest_face;
  for (int k = 0; k < 100; ++k) {
    int worst = -1;
    double worst_phi = -tol;
    for (int b = 0; b < m_count; ++b) {
      const double phi = SignedDistanceEstimate(face(b), q);
      if (phi < worst_phi) {
        worst_phi = phi;
        worst = b;
      }
    }
    const double own = SignedDistanceEstimate(face(current), q);
    if (worst < 0 && std::abs(own) <= tol) break;
    if (worst < 0) worst = current;
    Vec3 next;
    if (!face(worst).NearestSurfacePoint(q, &next)) break;
    q = next;
    current = worst;
  }
  return q;
}

}  // namespace bladepath
