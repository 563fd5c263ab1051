#include "problems/certify/banded_lu.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace bladepath::certify {

BandedLu::BandedLu(int n, int lower, int upper)
    : n_(n),
      kl_(lower),
      ku_(upper),
      width_(2 * lower + upper + 1),
      a_(static_cast<size_t>(std::max(n, 0)) * (2 * lower + upper + 1), 0.0),
      pivot_(std::max(n, 0), 0) {
  if (n < 0 || lower < 0 || upper < 0) {
    throw std::invalid_argument("BandedLu: negative size or bandwidth");
  }
}

void BandedLu::Add(int r, int c, double v) {
  if (r < 0 || c < 0 || r >= n_ || c >= n_ || c - r < -kl_ || c - r > ku_) {
    throw std::out_of_range("BandedLu::Add: (" + std::to_string(r) + ", " +
                            std::to_string(c) + ") is off the band");
  }
  At(r, c) += v;
}

bool BandedLu::Factor() {
  for (int j = 0; j < n_; ++j) {
    const int last = std::min(n_ - 1, j + kl_);
    int p = j;
    for (int r = j + 1; r <= last; ++r) {
      if (std::abs(At(r, j)) > std::abs(At(p, j))) p = r;
    }
    pivot_[j] = p;
    const double pivot = At(p, j);
    if (!(pivot != 0.0 && std::isfinite(pivot))) return false;
    // Row p reaches column p + ku <= j + kl + ku; the multipliers left of
    // column j stay where they are (LAPACK's storage of L).
    const int end = std::min(n_ - 1, j + kl_ + ku_);
    if (p != j) {
      for (int c = j; c <= end; ++c) std::swap(At(j, c), At(p, c));
    }
    for (int r = j + 1; r <= last; ++r) {
      const double l = At(r, j) / At(j, j);
      At(r, j) = l;
      if (l == 0.0) continue;
      for (int c = j + 1; c <= end; ++c) At(r, c) -= l * At(j, c);
    }
  }
  return true;
}

Eigen::VectorXd BandedLu::Solve(const Eigen::VectorXd& b) const {
  Eigen::VectorXd x = b;
  for (int j = 0; j < n_; ++j) {
    if (pivot_[j] != j) std::swap(x[j], x[pivot_[j]]);
    const int last = std::min(n_ - 1, j + kl_);
    for (int r = j + 1; r <= last; ++r) x[r] -= At(r, j) * x[j];
  }
  for (int j = n_ - 1; j >= 0; --j) {
    const int end = std::min(n_ - 1, j + kl_ + ku_);
    double s = x[j];
    for (int c = j + 1; c <= end; ++c) s -= At(j, c) * x[c];
    x[j] = s / At(j, j);
  }
  return x;
}

}  // namespace bladepath::certify
