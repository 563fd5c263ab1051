#include "problems/face.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace bladepath {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The distance problem min |x - p|^2 s.t. F(x) = 0 in A's eigenbasis: the
// stationary points are x_j(mu) = (y_j - mu beta_j / 2) / (1 + mu lambda_j),
// the roots of g(mu) = F(x(mu)) (a trust-region-like secular equation).
struct Secular {
  const Vec3& lambda;
  const Vec3& beta;
  const Vec3& y;
  double c;

  Vec3 Point(double mu) const {
    Vec3 x;
    for (int j = 0; j < 3; ++j) {
      x[j] = (y[j] - 0.5 * mu * beta[j]) / (1.0 + mu * lambda[j]);
    }
    return x;
  }
  double Value(double mu) const {
    const Vec3 x = Point(mu);
    double g = c;
    for (int j = 0; j < 3; ++j) g += (lambda[j] * x[j] + beta[j]) * x[j];
    return g;
  }
  // g'(mu) = -2 sum_j (lambda_j x_j + beta_j / 2)^2 / (1 + mu lambda_j).
  double Derivative(double mu) const {
    const Vec3 x = Point(mu);
    double d = 0.0;
    for (int j = 0; j < 3; ++j) {
      const double r = lambda[j] * x[j] + 0.5 * beta[j];
      d -= 2.0 * r * r / (1.0 + mu * lambda[j]);
    }
    return d;
  }
};

// Root of g in (a, b) given g(a) = ga and g(b) = gb of opposite signs:
// Newton, safeguarded by the bracket. A Newton step that leaves the bracket
// (g's poles make that common from its middle) is replaced by the
// Illinois false-position step, and a stalled one by bisection, so the
// bracket shrinks superlinearly either way. It stops where Newton's
// correction is below round-off: that is full double precision.
double SolveBracketed(const Secular& s, double a, double b, double ga,
                      double gb) {
  if (ga == 0.0) return a;
  if (gb == 0.0) return b;
  // mu's own scale: x(mu) moves by a relative eps where mu * lambda does.
  const double scale = 1.0 / s.lambda.cwiseAbs().maxCoeff();
  int same_end = 0;  // > 0: a moved that many times in a row; < 0: b
  double mu = a - ga * (b - a) / (gb - ga);
  if (!(mu > std::min(a, b) && mu < std::max(a, b))) mu = 0.5 * (a + b);
  for (int it = 0; it < 400; ++it) {
    const double g = s.Value(mu);
    if (g == 0.0) return mu;
    if ((g > 0) == (ga > 0)) {
      a = mu;
      ga = g;
      if (same_end < 0) same_end = 0;
      if (++same_end >= 2) gb *= 0.5;  // Illinois: move the stuck end
    } else {
      b = mu;
      gb = g;
      if (same_end > 0) same_end = 0;
      if (--same_end <= -2) ga *= 0.5;
    }
    const double lo = std::min(a, b), hi = std::max(a, b);
    const double resolution = 4.0 * std::numeric_limits<double>::epsilon() *
                              std::max(std::abs(mu), scale);
    if (hi - lo <= resolution) return mu;
    const double d = s.Derivative(mu);
    const double step = (d != 0.0) ? g / d : kInf;
    // Newton's correction is below round-off: mu is the root.
    if (std::abs(step) <= resolution) return mu;
    double next = mu - step;
    if (!(next > lo && next < hi)) next = a - ga * (b - a) / (gb - ga);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    mu = next;
  }
  return mu;
}

// Searches from mu = 0 towards `bound` (finite pole or +-inf) for a sign
// change of g; returns false if g keeps its sign (hard case or no root).
bool Bracket(const Secular& s, double g0, double bound, double* a, double* b,
             double* ga, double* gb) {
  const double d0 = s.Derivative(0.0);
  double scale = (d0 != 0.0) ? std::abs(g0 / d0) : 1.0;
  if (!(scale > 0.0) || !std::isfinite(scale)) scale = 1.0;
  const double dir = bound > 0 ? 1.0 : -1.0;
  double prev = 0.0, gprev = g0;
  for (int k = 0; k < 2100; ++k) {
    double mu;
    if (std::isfinite(bound)) {
      // Approach the pole geometrically from the Newton estimate.
      const double first = std::min(std::abs(bound) * 0.5, scale);
      mu = (k == 0) ? dir * first : bound - (bound - prev) * 0.5;
      if (mu == prev || mu == bound) return false;
    } else {
      mu = dir * scale * std::ldexp(1.0, k);
      if (!std::isfinite(mu)) return false;
    }
    const double g = s.Value(mu);
    if (!std::isfinite(g)) return false;
    if ((g > 0) != (gprev > 0) || g == 0.0) {
      *a = prev;
      *b = mu;
      *ga = gprev;
      *gb = g;
      return true;
    }
    prev = mu;
    gprev = g;
  }
  return false;
}

}  // namespace

QuadricFace::QuadricFace(std::string name, const QuadricCoefficients& q,
                         const std::string& field)
    : Face(std::move(name)), q_(q) {
  q_.A = 0.5 * (q.A + q.A.transpose());
  if (!q_.A.allFinite() || !q_.b.allFinite() || !std::isfinite(q_.c)) {
    throw InputError(field, "coefficients must be finite numbers");
  }
  if (q_.A.isZero(0.0) && q_.b.isZero(0.0)) {
    throw InputError(field, "degenerate face: A = 0 and b = 0");
  }
  Eigen::SelfAdjointEigenSolver<Mat3> eig(q_.A);
  eigvecs_ = eig.eigenvectors();
  eigvals_ = eig.eigenvalues();
  const double largest = eigvals_.cwiseAbs().maxCoeff();
  for (int j = 0; j < 3; ++j) {
    // Round-off in the decomposition must not invent a pole.
    if (std::abs(eigvals_[j]) <= 1e-14 * largest) eigvals_[j] = 0.0;
  }
  b_eig_ = eigvecs_.transpose() * q_.b;
}

double QuadricFace::Value(const Vec3& p) const {
  return p.dot(q_.A * p) + q_.b.dot(p) + q_.c;
}

Vec3 QuadricFace::Gradient(const Vec3& p) const {
  return 2.0 * (q_.A * p) + q_.b;
}

Mat3 QuadricFace::Hessian(const Vec3& /*p*/) const { return 2.0 * q_.A; }

bool QuadricFace::NearestSurfacePoint(const Vec3& p, Vec3* nearest) const {
  const double f = Value(p);
  if (f == 0.0) {
    *nearest = p;
    return true;
  }
  if (eigvals_.isZero(0.0)) {  // a plane: closed form
    *nearest = p - f / q_.b.squaredNorm() * q_.b;
    return true;
  }
  const Vec3 y = eigvecs_.transpose() * p;
  const Secular s{eigvals_, b_eig_, y, q_.c};
  // g decreases on the interval where I + mu A > 0; its root there is the
  // global minimiser (the S-lemma), and it lies on the side sign(F(p)).
  double lo = -kInf, hi = kInf;
  for (int j = 0; j < 3; ++j) {
    if (eigvals_[j] > 0) lo = std::max(lo, -1.0 / eigvals_[j]);
    if (eigvals_[j] < 0) hi = std::min(hi, -1.0 / eigvals_[j]);
  }
  const double bound = f > 0 ? hi : lo;
  double a, b, ga, gb;
  if (Bracket(s, f, bound, &a, &b, &ga, &gb)) {
    const double mu = SolveBracketed(s, a, b, ga, gb);
    *nearest = eigvecs_ * s.Point(mu);
    return true;
  }
  if (!std::isfinite(bound)) return false;
  // Hard case: p lies on a symmetry set (e.g. a cylinder's axis). At the pole
  // the components in the pole's eigenspace are free: they lie on a sphere
  // about y's own components.
  const double mu = bound;
  const double lambda_star = -1.0 / mu;
  Vec3 x = y;
  double rest = q_.c;
  int free_index = -1;
  double free_linear = 0.0;
  for (int j = 0; j < 3; ++j) {
    if (eigvals_[j] != 0.0 &&
        std::abs(eigvals_[j] - lambda_star) <= 1e-12 * std::abs(lambda_star)) {
      if (free_index < 0) free_index = j;
      x[j] = y[j];
      free_linear += b_eig_[j] * b_eig_[j] / (4.0 * lambda_star);
      rest -= 0.0;
    } else {
      x[j] = (y[j] - 0.5 * mu * b_eig_[j]) / (1.0 + mu * eigvals_[j]);
      rest += (eigvals_[j] * x[j] + b_eig_[j]) * x[j];
    }
  }
  if (free_index < 0) return false;
  // lambda* sum (x_j + beta_j / 2 lambda*)^2 = -rest + sum beta_j^2 / 4 lambda*
  const double r2 = (-rest + free_linear) / lambda_star;
  if (!(r2 >= 0.0)) return false;
  for (int j = 0; j < 3; ++j) {
    if (eigvals_[j] != 0.0 &&
        std::abs(eigvals_[j] - lambda_star) <= 1e-12 * std::abs(lambda_star)) {
      x[j] = -b_eig_[j] / (2.0 * lambda_star);
    }
  }
  x[free_index] += std::sqrt(r2);
  *nearest = eigvecs_ * x;
  return true;
}

std::vector<Vec3> QuadricFace::SurfaceStationaryPoints(const Vec3& p) const {
  std::vector<Vec3> points;
  Vec3 nearest;
  if (NearestSurfacePoint(p, &nearest)) points.push_back(nearest);
  if (eigvals_.isZero(0.0)) return points;
  // The other roots of g lie between the poles -1/lambda_j: sample each
  // interval (mapped to a bounded variable) for sign changes.
  const Vec3 y = eigvecs_.transpose() * p;
  const Secular s{eigvals_, b_eig_, y, q_.c};
  std::vector<double> poles;
  for (int j = 0; j < 3; ++j) {
    if (eigvals_[j] != 0.0) poles.push_back(-1.0 / eigvals_[j]);
  }
  std::sort(poles.begin(), poles.end());
  poles.erase(std::unique(poles.begin(), poles.end()), poles.end());
  std::vector<double> edges = {-kInf};
  edges.insert(edges.end(), poles.begin(), poles.end());
  edges.push_back(kInf);
  constexpr int kSamples = 48;
  for (size_t k = 0; k + 1 < edges.size(); ++k) {
    const double lo = edges[k], hi = edges[k + 1];
    if (lo < 0.0 && hi > 0.0) continue;  // the nearest point's interval
    // mu(u) for u in (0, 1): affine on finite intervals, logarithmic tails.
    const double width = std::isfinite(lo) && std::isfinite(hi) ? hi - lo : 1.0;
    auto mu_of = [&](double u) {
      if (std::isfinite(lo) && std::isfinite(hi)) return lo + u * (hi - lo);
      if (std::isfinite(lo)) return lo + width * u / (1.0 - u);
      return hi - width * (1.0 - u) / u;
    };
    double prev_mu = mu_of(0.5 / kSamples);
    double prev_g = s.Value(prev_mu);
    for (int i = 1; i < kSamples; ++i) {
      const double mu = mu_of((i + 0.5) / kSamples);
      const double g = s.Value(mu);
      if (std::isfinite(g) && std::isfinite(prev_g) &&
          (g > 0) != (prev_g > 0)) {
        const double root = SolveBracketed(s, prev_mu, mu, prev_g, g);
        points.push_back(eigvecs_ * s.Point(root));
      }
      prev_mu = mu;
      prev_g = g;
    }
  }
  return points;
}

Eigen::Vector2d PrincipalCurvatures(const Face& face, const Vec3& p) {
  const Vec3 g = face.Gradient(p);
  const double norm = g.norm();
  if (!(norm > 0.0)) {
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  }
  const Vec3 n = g / norm;
  // Orthonormal tangent basis.
  Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t1 = n.cross(helper).normalized();
  const Vec3 t2 = n.cross(t1);
  Eigen::Matrix<double, 3, 2> t;
  t << t1, t2;
  // Outward normal is -grad F / |grad F|, so k(t) = -t^T H t / |grad F|.
  const Eigen::Matrix2d shape = -(t.transpose() * face.Hessian(p) * t) / norm;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(shape);
  return eig.eigenvalues();
}

Vec3 ProjectAlongGradient(const Face& face, const Vec3& p) {
  Vec3 q = p;
  for (int it = 0; it < 8; ++it) {
    const double f = face.Value(q);
    const Vec3 g = face.Gradient(q);
    const double g2 = g.squaredNorm();
    if (g2 == 0.0) break;
    const Vec3 step = (f / g2) * g;
    q -= step;
    if (step.norm() <= 1e-16 * (1.0 + q.norm())) break;
  }
  return q;
}

}  // namespace bladepath
