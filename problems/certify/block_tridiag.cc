#include "problems/certify/block_tridiag.h"

#include <Eigen/LU>
#include <cmath>

#include "problems/certify/rounding.h"

namespace bladepath::certify {
namespace {

// l^{-1} y and l^{-T} y for a lower triangular 3x3 l (fixed size, by hand:
// Eigen's triangular solve takes its general path here).
Vec3 LowerSolve(const Mat3& l, const Vec3& y) {
  Vec3 x;
  x[0] = y[0] / l(0, 0);
  x[1] = (y[1] - l(1, 0) * x[0]) / l(1, 1);
  x[2] = (y[2] - l(2, 0) * x[0] - l(2, 1) * x[1]) / l(2, 2);
  return x;
}
Vec3 LowerTransposeSolve(const Mat3& l, const Vec3& y) {
  Vec3 x;
  x[2] = y[2] / l(2, 2);
  x[1] = (y[1] - l(2, 1) * x[2]) / l(1, 1);
  x[0] = (y[0] - l(1, 0) * x[1] - l(2, 0) * x[2]) / l(0, 0);
  return x;
}
Mat3 LowerSolve(const Mat3& l, const Mat3& y) {
  Mat3 x;
  for (int c = 0; c < 3; ++c) x.col(c) = LowerSolve(l, Vec3(y.col(c)));
  return x;
}
Mat3 LowerTransposeSolve(const Mat3& l, const Mat3& y) {
  Mat3 x;
  for (int c = 0; c < 3; ++c) x.col(c) = LowerTransposeSolve(l, Vec3(y.col(c)));
  return x;
}

bool Usable(double v, bool guard_underflow) {
  if (!std::isfinite(v)) return false;
  return !guard_underflow || v == 0.0 || std::abs(v) >= 1e-140;
}

}  // namespace

bool BlockTridiagCholesky::Factor(const std::vector<Mat3>& diag, double off,
                                  bool guard_underflow) {
  const int m = static_cast<int>(diag.size());
  l_.assign(m, Mat3::Zero());
  c_.assign(m, Mat3::Zero());
  for (int i = 0; i < m; ++i) {
    Mat3& c = c_[i];
    if (i > 0) {
      // C_i L_{i-1}^T = off I, solved column by column.
      const Mat3& lp = l_[i - 1];
      for (int r = 0; r < 3; ++r) {
        for (int j = 0; j < 3; ++j) {
          double v = r == j ? off : 0.0;
          for (int k = 0; k < j; ++k) v -= c(r, k) * lp(j, k);
          c(r, j) = v / lp(j, j);
          if (!Usable(c(r, j), guard_underflow)) return false;
        }
      }
    }
    Mat3& l = l_[i];
    for (int j = 0; j < 3; ++j) {
      double s = diag[i](j, j);
      if (i > 0) {
        for (int k = 0; k < 3; ++k) s -= c(j, k) * c(j, k);
      }
      for (int k = 0; k < j; ++k) s -= l(j, k) * l(j, k);
      if (!(s > 0.0) || !std::isfinite(s)) return false;
      l(j, j) = std::sqrt(s);
      if (!Usable(l(j, j), guard_underflow) || l(j, j) == 0.0) return false;
      for (int r = j + 1; r < 3; ++r) {
        double v = diag[i](r, j);
        if (i > 0) {
          for (int k = 0; k < 3; ++k) v -= c(r, k) * c(j, k);
        }
        for (int k = 0; k < j; ++k) v -= l(r, k) * l(j, k);
        l(r, j) = v / l(j, j);
        if (!Usable(l(r, j), guard_underflow)) return false;
      }
    }
  }
  return true;
}

void BlockTridiagCholesky::Solve(BlockVector* x) const {
  const int m = blocks();
  // Forward: L z = y.
  for (int i = 0; i < m; ++i) {
    Vec3 y = x->row(i).transpose();
    if (i > 0) y -= c_[i] * x->row(i - 1).transpose();
    x->row(i) = LowerSolve(l_[i], y).transpose();
  }
  // Backward: L^T x = z.
  for (int i = m - 1; i >= 0; --i) {
    Vec3 z = x->row(i).transpose();
    if (i + 1 < m) z -= c_[i + 1].transpose() * x->row(i + 1).transpose();
    x->row(i) = LowerTransposeSolve(l_[i], z).transpose();
  }
}

void BlockTridiagCholesky::InverseColumn(int j, std::vector<Mat3>* out) const {
  const int m = blocks();
  out->assign(m, Mat3::Zero());
  std::vector<Mat3>& x = *out;
  // Forward: L Z = E_j, zero above block j.
  x[j] = LowerSolve(l_[j], Mat3(Mat3::Identity()));
  for (int i = j + 1; i < m; ++i) {
    const Mat3 y = -c_[i] * x[i - 1];
    x[i] = LowerSolve(l_[i], y);
  }
  // Backward: L^T X = Z.
  for (int i = m - 1; i >= 0; --i) {
    Mat3 z = x[i];
    if (i + 1 < m) z -= c_[i + 1].transpose() * x[i + 1];
    x[i] = LowerTransposeSolve(l_[i], z);
  }
}

double BlockTridiagCholesky::LogDet() const {
  // One logarithm per block where its pivots' product is a normal number
  // (the barrier only steers the ascent; VerifyBound proves).
  double s = 0.0;
  for (const Mat3& l : l_) {
    const double d = l(0, 0) * l(1, 1) * l(2, 2);
    s += std::isnormal(d)
             ? std::log(d)
             : std::log(l(0, 0)) + std::log(l(1, 1)) + std::log(l(2, 2));
  }
  return 2.0 * s;
}

double VerifiedMinEigenvalue(const std::vector<Mat3>& diag,
                             const std::vector<Mat3>& diag_abs, double off,
                             double shift, int roundings) {
  if (!(shift > 0.0) || !std::isfinite(shift)) return 0.0;
  const int m = static_cast<int>(diag.size());
  std::vector<Mat3> shifted(diag);
  // E1: the entries of H - shift I as computed differ from the exact ones
  // by at most gamma_k (|terms| + shift) each, k = roundings (3 for one
  // row per waypoint: its product, its sum and the shift); its 2-norm is at
  // most its largest absolute row sum (only the diagonal blocks carry error).
  double row_abs_max = 0.0;
  double diag_max = 0.0;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < 3; ++j) {
      shifted[i](j, j) = diag[i](j, j) - shift;
      double row = shift;
      for (int k = 0; k < 3; ++k) row += diag_abs[i](j, k);
      row_abs_max = std::max(row_abs_max, row);
      diag_max = std::max(diag_max, std::abs(shifted[i](j, j)));
    }
  }
  BlockTridiagCholesky chol;
  if (!chol.Factor(shifted, off, /*guard_underflow=*/true)) return 0.0;
  // Demmel / Higham Thm 10.3 for a band of half-width w = 5: the computed
  // factor satisfies R^T R = A + dA, |dA_ij| <= g/(1-g) sqrt(a_ii a_jj),
  // g = gamma_{w+1}; taken with gamma_16. dA lies in the band of 2w+1 = 11
  // diagonals, so ||dA||_2 <= 11 g/(1-g) max a_ii. Row sums use
  // 1.01 factors for their own rounding.
  const double g = Gamma(16);
  const double chol_err = 11.0 * g / (1.0 - g) * diag_max * 1.01;
  const double entry_err = Gamma(std::max(3, roundings)) * row_abs_max * 1.01;
  const double margin =
      AboveRounded(chol_err + entry_err + 3 * m * kUnderflowAllowance);
  const double mu = BelowRounded(shift - margin);
  return mu > 0.0 ? mu : 0.0;
}

SchurSweeps MakeSchurSweeps(const std::vector<Mat3>& diag, double off) {
  const int m = static_cast<int>(diag.size());
  const double off2 = off * off;
  SchurSweeps sw;
  std::vector<Mat3> s(m), t(m);
  sw.s_inv.resize(m);
  sw.t_inv.resize(m);
  sw.x_diag.resize(m);
  for (int i = 0; i < m; ++i) {
    s[i] = i == 0 ? diag[0] : Mat3(diag[i] - off2 * sw.s_inv[i - 1]);
    sw.s_inv[i] = s[i].inverse();
  }
  for (int i = m - 1; i >= 0; --i) {
    t[i] = i == m - 1 ? diag[i] : Mat3(diag[i] - off2 * sw.t_inv[i + 1]);
    sw.t_inv[i] = t[i].inverse();
  }
  for (int i = 0; i < m; ++i) sw.x_diag[i] = (s[i] + t[i] - diag[i]).inverse();
  return sw;
}

}  // namespace bladepath::certify
