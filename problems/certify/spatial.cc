#include "problems/certify/spatial.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cfloat>
#include <cmath>

#include "problems/certify/ball.h"
#include "problems/certify/block_tridiag.h"
#include "problems/certify/dual_terms.h"

namespace bladepath::certify {
namespace {

// z = x * y exactly (Ogita-Rump-Oishi: the FMA gives the product's error).
bool ExactProduct(double x, double y, double* z) {
  *z = x * y;
  if (!std::isfinite(*z)) return false;
  if (std::fma(x, y, -*z) != 0.0) return false;
  // A tiny product may have lost bits to gradual underflow.
  return *z == 0.0 ? (x == 0.0 || y == 0.0) : std::abs(*z) >= DBL_MIN;
}

// z = x + y exactly (Knuth's TwoSum gives the sum's error).
bool ExactSum(double x, double y, double* z) {
  *z = x + y;
  if (!std::isfinite(*z)) return false;
  const double bp = *z - x;
  const double ap = *z - bp;
  return (x - ap) + (y - bp) == 0.0;
}

}  // namespace

bool CutQuadric(const Cut& cut, QuadricCoefficients* q) {
  if (!cut.a.allFinite() || !std::isfinite(cut.lo) || !std::isfinite(cut.hi) ||
      !(cut.lo < cut.hi) || cut.a.isZero(0.0) || cut.side < -1 ||
      cut.side > 1) {
    return false;
  }
  if (cut.side != 0) {
    // Negation is exact: the half-space's coefficients are stored values.
    q->A.setZero();
    q->b = cut.side < 0 ? cut.a : Vec3(-cut.a);
    q->c = cut.side < 0 ? -cut.lo : cut.hi;
    return true;
  }
  double sum;
  if (!ExactSum(cut.lo, cut.hi, &sum)) return false;
  if (!ExactProduct(cut.lo, cut.hi, &q->c)) return false;
  for (int j = 0; j < 3; ++j) {
    if (!ExactProduct(-sum, cut.a[j], &q->b[j])) return false;
    for (int k = 0; k < 3; ++k) {
      if (!ExactProduct(cut.a[j], cut.a[k], &q->A(j, k))) return false;
    }
  }
  return true;
}

bool GridDirection(const Vec3& direction, Vec3* a) {
  const double n = direction.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return false;
  for (int j = 0; j < 3; ++j) {
    (*a)[j] = std::ldexp(std::round(std::ldexp(direction[j] / n, 20)), -20);
  }
  return !a->isZero(0.0);
}

bool GridInterval(double* lo, double* hi, double* at) {
  const double big = std::max(std::abs(*lo), std::abs(*hi));
  if (!std::isfinite(big) || !(big > 1e-200)) return false;
  int e;
  std::frexp(big, &e);  // big < 2^e
  const double q = std::ldexp(1.0, e - 24);
  *lo = std::floor(*lo / q) * q;
  *hi = std::ceil(*hi / q) * q;
  *at = std::round(*at / q) * q;
  return *lo < *at && *at < *hi;
}

std::vector<Mat3> InverseDiagonalBlocks(const std::vector<Mat3>& diag,
                                        double off) {
  return MakeSchurSweeps(diag, off).x_diag;
}

bool GapDirections(const std::vector<Mat3>& spread,
                   const std::vector<Mat3>& concave, std::vector<double>* value,
                   std::vector<Vec3>* direction) {
  // Near the dual optimum S_w = [H^{-1}]_ww is the relaxation's spread of
  // waypoint w up to the barrier's scale. The gap is the faces' terms
  // taken over that spread, tr(C_w S_w) with C_w = -sum lambda A: per
  // waypoint, the largest eigenvalue of S^1/2 C S^1/2 and its direction.
  const int m = static_cast<int>(spread.size());
  if (m == 0 || static_cast<int>(concave.size()) != m) return false;
  value->assign(m, 0.0);
  direction->assign(m, Vec3::Zero());
  for (int i = 0; i < m; ++i) {
    const Mat3& block = spread[i];
    if (!block.allFinite()) return false;
    const Eigen::SelfAdjointEigenSolver<Mat3> sp(0.5 *
                                                 (block + block.transpose()));
    const Vec3 root = sp.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    const Mat3 half =
        sp.eigenvectors() * root.asDiagonal() * sp.eigenvectors().transpose();
    const Mat3 weighted = half * concave[i] * half;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(
        0.5 * (weighted + weighted.transpose()));
    const Vec3 v = half * eig.eigenvectors().col(2);
    if (eig.eigenvalues()[2] > 0.0 && v.norm() > 0.0) {
      (*value)[i] = eig.eigenvalues()[2];
      (*direction)[i] = v.normalized();
    }
  }
  return true;
}

bool CutRange(const std::vector<Cut>& cuts, int waypoint, const Vec3& a,
              double* lo, double* hi) {
  bool found = false;
  for (const Cut& c : cuts) {
    if (c.waypoint != waypoint || c.a != a || c.side != 0) continue;
    *lo = found ? std::max(*lo, c.lo) : c.lo;
    *hi = found ? std::min(*hi, c.hi) : c.hi;
    found = true;
  }
  return found;
}

// Splits of one waypoint before the choice turns to the discounted gap
// value (ChooseSplit): with the discount from the first split, cones of the
// cross-check that certified without it took up to 50 times longer, and
// some no longer certified within 10 s.
constexpr int kSlabsBeforeDiscount = 8;

bool ChooseSplit(const QuadricPath& qp, const Assignment& sigma,
                 const std::vector<Cut>& cuts, const Eigen::VectorXd& lambda,
                 const Path& minimiser, double energy, SpatialSplit* split) {
  internal::Terms terms;
  std::string why;
  const int m = qp.num_free;
  if (minimiser.rows() != m + 2 ||
      lambda.size() != m + static_cast<int>(cuts.size()) ||
      !internal::MakeTerms(qp, sigma, cuts, &terms, &why)) {
    return false;
  }
  std::vector<Mat3> diag;
  internal::BuildDiag(qp, terms, lambda, &diag, nullptr);
  std::vector<Mat3> concave(m, Mat3::Zero());
  for (const internal::Row& r : terms.rows) {
    if (r.index < m) concave[r.waypoint] -= lambda[r.index] * r.q.A;
  }
  const std::vector<Mat3> spread = InverseDiagonalBlocks(diag, internal::kOff);
  std::vector<double> value;
  std::vector<Vec3> dirs;
  if (!GapDirections(spread, concave, &value, &dirs)) return false;
  double l_star, error;
  internal::SoundLagrangian(qp, terms, lambda, minimiser, &l_star, &error);
  const double slack = std::max(energy - l_star, 0.0);
  // The waypoint of the largest gap value; once that waypoint carries
  // kSlabsBeforeDiscount slabs, the largest gap value discounted where a
  // waypoint's present range along its direction is narrower than the
  // relaxation's reach there (the half-width sqrt(2 slack a^T S_w a) of
  // L's ellipsoid at `energy`) by their ratio: a waypoint already confined
  // to a thin slab gains little from another split.
  SpatialSplit best, plain;
  double best_score = 0.0, plain_score = 0.0;
  for (int w = 0; w < m; ++w) {
    if (!(value[w] > 0.0)) continue;
    SpatialSplit s;
    s.waypoint = w;
    s.from_ball = true;
    for (const Cut& c : cuts) {
      if (c.side == 0 && c.waypoint == w &&
          std::abs(c.a.dot(dirs[w])) >= 0.95 * c.a.norm()) {
        s.a = c.a;
        s.from_ball = false;
        break;
      }
    }
    if (s.from_ball) {
      if (!GridDirection(dirs[w], &s.a) ||
          !BallRange(qp, w, s.a, energy, &s.lo, &s.hi)) {
        continue;
      }
      s.range_energy = energy;
    } else if (!CutRange(cuts, w, s.a, &s.lo, &s.hi)) {
      continue;
    }
    const double a2 = s.a.squaredNorm();
    const double reach2 = 2.0 * slack * s.a.dot(spread[w] * s.a) / a2;
    const double half = 0.5 * (s.hi - s.lo);
    const double discounted =
        value[w] * std::min(1.0, half / std::sqrt(reach2));
    if (discounted > best_score) {
      best_score = discounted;
      best = s;
    }
    if (value[w] > plain_score) {
      plain_score = value[w];
      plain = s;
    }
  }
  if (plain.waypoint >= 0) {
    int slabs = 0;
    for (const Cut& c : cuts) {
      slabs += c.side == 0 && c.waypoint == plain.waypoint;
    }
    if (slabs < kSlabsBeforeDiscount) best = plain;
  }
  if (best.waypoint < 0) return false;
  SpatialSplit s = best;
  const int w = s.waypoint;
  const double width = s.hi - s.lo;
  const double x = s.a.dot(minimiser.row(w + 1).transpose());
  s.at = std::clamp(x, s.lo + 0.2 * width, s.hi - 0.2 * width);
  if (!GridInterval(&s.lo, &s.hi, &s.at)) return false;
  QuadricCoefficients q;
  if (!CutQuadric(Cut{w, s.a, s.lo, s.at}, &q) ||
      !CutQuadric(Cut{w, s.a, s.at, s.hi}, &q)) {
    return false;
  }
  *split = s;
  return true;
}

bool NarrowSplit(const std::vector<Cut>& cuts, const Path& minimiser,
                 SpatialSplit* split) {
  SpatialSplit s = *split;
  if (!CutRange(cuts, s.waypoint, s.a, &s.lo, &s.hi)) return false;
  s.from_ball = false;
  s.range_energy = 0.0;
  const double width = s.hi - s.lo;
  const double x = s.a.dot(minimiser.row(s.waypoint + 1).transpose());
  s.at = std::clamp(x, s.lo + 0.2 * width, s.hi - 0.2 * width);
  if (!GridInterval(&s.lo, &s.hi, &s.at)) return false;
  QuadricCoefficients q;
  if (!CutQuadric(Cut{s.waypoint, s.a, s.lo, s.at}, &q) ||
      !CutQuadric(Cut{s.waypoint, s.a, s.at, s.hi}, &q)) {
    return false;
  }
  *split = s;
  return true;
}

}  // namespace bladepath::certify
