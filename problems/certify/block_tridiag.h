#pragma once

#include <vector>

#include "problems/types.h"

namespace bladepath::certify {

// Row i holds 3-block i of a block vector.
using BlockVector = Path;

// Cholesky factor of a symmetric block-tridiagonal matrix with 3x3 diagonal
// blocks D_i and off-diagonal blocks off * I: H = LL^T with L block lower
// bidiagonal (diagonal L_i, sub-diagonal C_i). Written as scalar loops that
// subtract one product at a time, so it is the floating-point Cholesky whose
// backward error docs/certify.md bounds (half-bandwidth w = 5).
class BlockTridiagCholesky {
 public:
  // False if a pivot is not positive and finite, or (with `guard_underflow`)
  // a nonzero factor entry is below 1e-140 in magnitude, where products
  // could underflow.
  bool Factor(const std::vector<Mat3>& diag, double off,
              bool guard_underflow = false);
  // x := H^{-1} x, in place.
  void Solve(BlockVector* x) const;
  // Block column j of H^{-1}: out[i] = [H^{-1}]_{ij}.
  void InverseColumn(int j, std::vector<Mat3>* out) const;
  double LogDet() const;
  int blocks() const { return static_cast<int>(l_.size()); }

 private:
  std::vector<Mat3> l_;  // lower triangular
  std::vector<Mat3> c_;  // c_[0] unused
};

// Meurant's two Schur-complement sweeps of the same H (as computed: no
// proof rests on them): S_i = D_i - off^2 S_{i-1}^-1 and T_i = D_i -
// off^2 T_{i+1}^-1, with the diagonal blocks [H^-1]_ii = (S_i + T_i -
// D_i)^-1.
struct SchurSweeps {
  std::vector<Mat3> s_inv, t_inv, x_diag;
};
SchurSweeps MakeSchurSweeps(const std::vector<Mat3>& diag, double off);

// A rigorous lower bound mu > 0 on lambda_min(H) for the exact matrix whose
// floating-point entries were `diag` (each entry d_jk computed with at most
// `roundings` (at least 3) roundings, the shift's included, from terms
// whose magnitudes sum to at most diag_abs[i](j, k))
// and the exact off-diagonal blocks off * I, from the floating Cholesky of
// H - shift I. Returns 0 if that Cholesky fails or the margin exceeds shift.
double VerifiedMinEigenvalue(const std::vector<Mat3>& diag,
                             const std::vector<Mat3>& diag_abs, double off,
                             double shift, int roundings = 3);

}  // namespace bladepath::certify
