#pragma once

// LU with partial pivoting of a banded square matrix (Gaussian elimination
// as LAPACK's dgbtf2 does it, written out): the polish's KKT matrix in
// waypoint order is banded, so a factor costs O(n) where a general sparse
// LU pays its symbolic analysis and bookkeeping on every step. Written here
// rather than called from LAPACK so that the bits do not depend on which
// BLAS the machine links (the polish's paths are the certificate's upper
// bound, and certificates compare byte for byte).
#include <Eigen/Core>
#include <vector>

namespace bladepath::certify {

class BandedLu {
 public:
  // An n x n matrix, zero but where -lower <= column - row <= upper.
  BandedLu(int n, int lower, int upper);

  // a(r, c) += v. Throws std::out_of_range off the band (or the matrix).
  void Add(int r, int c, double v);
  // Factors in place. False if a pivot column is zero or not finite.
  bool Factor();
  // x with A x = b, after Factor() returned true.
  Eigen::VectorXd Solve(const Eigen::VectorXd& b) const;

 private:
  double& At(int r, int c) { return a_[r * width_ + (c - r + kl_)]; }
  double At(int r, int c) const { return a_[r * width_ + (c - r + kl_)]; }

  int n_, kl_, ku_;
  // Row r keeps columns r - kl .. r + kl + ku: the band, and the upper
  // triangle's fill-in from row exchanges.
  int width_;
  std::vector<double> a_;
  std::vector<int> pivot_;  // row exchanged with row j at step j
};

}  // namespace bladepath::certify
