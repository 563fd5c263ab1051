// Geometry helpers of the Ceres backend: normalised face values, face
// assignment, exact projections and the multi-start initial paths.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "problems/types.h"
#include "solvers/ceres/ceres_internal.h"

namespace bladepath::ceres_backend {
namespace {

constexpr double kMinGradient = 1e-12;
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

// Non-quadric faces: march then bisect on Value along the ray.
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
  if (gn < kMinGradient) return q;
  double step = 4.0 * std::numeric_limits<double>::epsilon() * (1.0 + q.norm());
  for (int k = 0; k < 40 && solid.Inside(q); ++k, step *= 2.0)
    q -= step * g / gn;
  return q;
}

}  // namespace

NormalisedValue Normalised(const Face& face, const Vec3& p) {
  NormalisedValue v;
  const double f = face.Value(p);
  const Vec3 g = face.Gradient(p);
  const double n = g.norm();
  if (n < kMinGradient) {
    v.phi = f / kMinGradient;  // on an axis: deep, direction undefined
    return v;
  }
  v.phi = f / n;
  // d(F/|g|) = g/|g| - F H g / |g|^3.
  v.grad = g / n - (f / (n * n * n)) * (face.Hessian(p) * g);
  return v;
}

namespace {

// phi only (no Hessian): assignment and violation checks run per waypoint.
double Phi(const Face& face, const Vec3& p) {
  const double n = face.Gradient(p).norm();
  return face.Value(p) / std::max(n, kMinGradient);
}

std::vector<double> FaceValues(const Solid& solid, const Vec3& p) {
  std::vector<double> phi(solid.num_faces());
  for (int m = 0; m < solid.num_faces(); ++m) phi[m] = Phi(solid.face(m), p);
  return phi;
}

}  // namespace

std::vector<double> FaceViolations(const Solid& solid, const Vec3& p,
                                   Feasibility feasibility) {
  const std::vector<double> phi = FaceValues(solid, p);
  std::vector<double> violation(phi.size());
  for (size_t m = 0; m < phi.size(); ++m) {
    if (feasibility == Feasibility::kOutside) {
      violation[m] = std::max(0.0, phi[m]);
    } else {
      double gap = std::abs(phi[m]);
      for (size_t b = 0; b < phi.size(); ++b) {
        if (b != m) gap = std::max(gap, -phi[b]);
      }
      violation[m] = gap;
    }
  }
  return violation;
}

int AssignFace(const Solid& solid, const Vec3& p, Feasibility feasibility) {
  const std::vector<double> v = FaceViolations(solid, p, feasibility);
  return static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
}

double ViolationProxy(const Solid& solid, const Vec3& p,
                      Feasibility feasibility) {
  const std::vector<double> v = FaceViolations(solid, p, feasibility);
  return *std::min_element(v.begin(), v.end());
}

Vec3 ProjectOutside(const Solid& solid, const Vec3& p) {
  if (!solid.Inside(p)) return p;
  // For a point inside, the nearest point over all face surfaces lies on
  // the boundary of S (the open ball up to it meets no surface).
  double best = kInf;
  Vec3 best_q = p;
  int best_face = 0;
  for (int m = 0; m < solid.num_faces(); ++m) {
    Vec3 q;
    if (!solid.face(m).NearestSurfacePoint(p, &q)) continue;
    const double d = (q - p).norm();
    if (d < best) {
      best = d;
      best_q = q;
      best_face = m;
    }
  }
  return NudgeOut(solid, best_q, best_face);
}

Vec3 ProjectOntoBoundary(const Solid& solid, const Vec3& p) {
  const int m_count = solid.num_faces();
  const double tol = 1e-13 * (1.0 + p.norm());
  auto on_boundary_part = [&](const Vec3& q, int m) {
    for (int b = 0; b < m_count; ++b) {
      if (b != m && Normalised(solid.face(b), q).phi < -tol) return false;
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
    if (!solid.face(m).NearestSurfacePoint(p, &q)) continue;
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
  int face = nearest_face;
  for (int k = 0; k < 100; ++k) {
    int worst = -1;
    double worst_phi = -tol;
    for (int b = 0; b < m_count; ++b) {
      const double phi = Normalised(solid.face(b), q).phi;
      if (phi < worst_phi) {
        worst_phi = phi;
        worst = b;
      }
    }
    const double own = Normalised(solid.face(face), q).phi;
    if (worst < 0 && std::abs(own) <= tol) break;
    if (worst < 0) worst = face;
    Vec3 next;
    if (!solid.face(worst).NearestSurfacePoint(q, &next)) break;
    q = next;
    face = worst;
  }
  return q;
}

double ExitDistance(const Solid& solid, const Vec3& p, const Vec3& u) {
  if (!solid.Inside(p)) return 0.0;
  const double reach = 4.0 * solid.bounding_box().Diagonal();
  double t_exit = kInf;
  for (int m = 0; m < solid.num_faces(); ++m) {
    const Face& face = solid.face(m);
    double t;
    if (const QuadricCoefficients* q = face.quadric()) {
      const double alpha = u.dot(q->A * u);
      const double beta = 2.0 * u.dot(q->A * p) + q->b.dot(u);
      t = FirstNonPositive(alpha, beta, face.Value(p));
    } else {
      t = FirstNonPositiveMarch(face, p, u, reach);
    }
    t_exit = std::min(t_exit, t);
  }
  return t_exit;
}

std::vector<Path> MultiStartPaths(const Problem& problem, int num_waypoints,
                                  int directions) {
  const Solid& solid = *problem.solid;
  Path straight(num_waypoints, 3);
  for (int i = 0; i < num_waypoints; ++i) {
    const double t = static_cast<double>(i) / (num_waypoints - 1);
    straight.row(i) =
        ((1.0 - t) * problem.start + t * problem.goal).transpose();
  }
  // Candidate 0: the seed's straight line itself; the continuation pushes
  // each inside waypoint out through its nearest face (by phi). On thin
  // parts this finds basins the push-outs below miss.
  std::vector<Path> paths{straight};
  // Candidate 1: every inside waypoint moved to its nearest boundary point.
  Path nearest = straight;
  for (int i = 1; i + 1 < num_waypoints; ++i) {
    const Vec3 p = straight.row(i).transpose();
    nearest.row(i) = ProjectOutside(solid, p).transpose();
  }
  paths.push_back(nearest);
  // Candidates 2..K+1: pushed out sideways, one side of the chord each.
  Vec3 a, b;
  PerpendicularPair((problem.goal - problem.start).normalized(), &a, &b);
  const double margin = 1e-6 * problem.Size();
  for (int k = 0; k < directions; ++k) {
    const double angle = 2.0 * M_PI * k / directions;
    const Vec3 u = std::cos(angle) * a + std::sin(angle) * b;
    Path path = straight;
    bool escaped = true;
    for (int i = 1; i + 1 < num_waypoints; ++i) {
      const Vec3 p = straight.row(i).transpose();
      const double t = ExitDistance(solid, p, u);
      if (!std::isfinite(t)) {
        escaped = false;
        break;
      }
      if (t > 0.0) path.row(i) = (p + (t + margin) * u).transpose();
    }
    if (escaped) paths.push_back(path);
  }
  return paths;
}

Path Resample(const Eigen::Ref<const Path>& path, int n) {
  const int m = static_cast<int>(path.rows());
  Path out(n, 3);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) * (m - 1) / (n - 1);
    const int j = std::min(static_cast<int>(s), m - 2);
    const double f = s - j;
    out.row(i) = (1.0 - f) * path.row(j) + f * path.row(j + 1);
  }
  out.row(0) = path.row(0);
  out.row(n - 1) = path.row(m - 1);
  return out;
}

ceres::LinearSolverType ChooseLinearSolver(const std::string& option,
                                           int num_waypoints,
                                           int dense_max_waypoints) {
  if (option == "auto") {
    return num_waypoints <= dense_max_waypoints ? ceres::DENSE_NORMAL_CHOLESKY
                                                : ceres::SPARSE_NORMAL_CHOLESKY;
  }
  if (option == "dense_qr") return ceres::DENSE_QR;
  if (option == "dense_normal_cholesky") return ceres::DENSE_NORMAL_CHOLESKY;
  if (option == "sparse_normal_cholesky") return ceres::SPARSE_NORMAL_CHOLESKY;
  throw InputError("ceres.linear_solver",
                   "unknown value '" + option +
                       "'; expected one of auto, dense_qr, "
                       "dense_normal_cholesky, sparse_normal_cholesky");
}

SolveStatus MapTermination(ceres::TerminationType type, bool time_exhausted) {
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return SolveStatus::kConverged;
    case ceres::NO_CONVERGENCE:
      return time_exhausted ? SolveStatus::kTimeLimit
                            : SolveStatus::kIterationLimit;
    case ceres::FAILURE:
    case ceres::USER_FAILURE:
      return SolveStatus::kNumericalError;
  }
  return SolveStatus::kNumericalError;
}

}  // namespace bladepath::ceres_backend
