// The polish's banded LU (problems/certify/banded_lu.h) against Eigen's
// dense LU, on random banded matrices and on KKT matrices whose diagonal
// has zeros (only row exchanges factor them).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <stdexcept>

#include "problems/certify/banded_lu.h"

namespace bladepath::certify {
namespace {

struct Banded {
  BandedLu lu;
  Eigen::MatrixXd dense;
};

Banded RandomBanded(int n, int kl, int ku, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Banded b{BandedLu(n, kl, ku), Eigen::MatrixXd::Zero(n, n)};
  for (int r = 0; r < n; ++r) {
    for (int c = std::max(0, r - kl); c <= std::min(n - 1, r + ku); ++c) {
      // A small diagonal: most columns pivot off it.
      const double v = r == c ? 0.01 * u(*rng) : u(*rng);
      b.lu.Add(r, c, v);
      b.dense(r, c) = v;
    }
  }
  return b;
}

TEST(BandedLu, SolvesRandomBandedSystemsAsDenseLuDoes) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int kl : {0, 1, 3, 4}) {
    for (int ku : {0, 2, 4}) {
      for (int n : {1, 2, 7, 40}) {
        Banded b = RandomBanded(n, kl, ku, &rng);
        const Eigen::VectorXd rhs =
            Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
        Eigen::FullPivLU<Eigen::MatrixXd> dense(b.dense);
        if (!dense.isInvertible()) continue;
        ASSERT_TRUE(b.lu.Factor()) << n << " " << kl << " " << ku;
        const Eigen::VectorXd x = b.lu.Solve(rhs);
        const Eigen::VectorXd expected = dense.solve(rhs);
        // Backward stable, so the forward error is within the condition
        // number's multiple of round-off.
        const Eigen::VectorXd sv = b.dense.jacobiSvd().singularValues();
        const double cond = sv[0] / sv[n - 1];
        EXPECT_LE((x - expected).norm(), 1e-13 * cond * expected.norm())
            << n << " " << kl << " " << ku;
        EXPECT_LE((b.dense * x - rhs).norm(), 1e-13 * b.dense.norm() * x.norm())
            << n << " " << kl << " " << ku;
      }
    }
  }
}

// A waypoint's KKT block [4 I g; g^T 0] chained by -2 I: the multiplier
// rows have zero diagonals, so without row exchanges the factor stops.
TEST(BandedLu, FactorsAKktChainWithZeroDiagonals) {
  const int m = 5;
  const int n = 4 * m;
  BandedLu lu(n, 4, 4);
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
  auto add = [&](int r, int c, double v) {
    lu.Add(r, c, v);
    dense(r, c) += v;
  };
  for (int i = 0; i < m; ++i) {
    const int a = 4 * i;
    // The multiplier first in its block: column a has a zero diagonal.
    for (int j = 1; j < 4; ++j) {
      add(a + j, a + j, 4.0);
      add(a, a + j, 0.5 * j);
      add(a + j, a, 0.5 * j);
      if (i + 1 < m) {
        add(a + j, a + 4 + j, -2.0);
        add(a + 4 + j, a + j, -2.0);
      }
    }
  }
  ASSERT_EQ(dense(0, 0), 0.0);
  ASSERT_TRUE(lu.Factor());
  const Eigen::VectorXd rhs = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
  const Eigen::VectorXd x = lu.Solve(rhs);
  EXPECT_LE((dense * x - rhs).norm(), 1e-12 * (1.0 + x.norm()));
}

TEST(BandedLu, RefusesASingularMatrix) {
  BandedLu lu(3, 1, 1);
  lu.Add(0, 0, 1.0);
  lu.Add(0, 1, 2.0);
  lu.Add(1, 0, 2.0);
  lu.Add(1, 1, 4.0);  // rows 0 and 1 dependent
  lu.Add(2, 2, 1.0);
  EXPECT_FALSE(lu.Factor());
}

TEST(BandedLu, RefusesEntriesOffTheBand) {
  BandedLu lu(4, 1, 2);
  EXPECT_NO_THROW(lu.Add(3, 2, 1.0));
  EXPECT_NO_THROW(lu.Add(0, 2, 1.0));
  EXPECT_THROW(lu.Add(0, 3, 1.0), std::out_of_range);
  EXPECT_THROW(lu.Add(3, 1, 1.0), std::out_of_range);
  EXPECT_THROW(lu.Add(4, 4, 1.0), std::out_of_range);
}

}  // namespace
}  // namespace bladepath::certify
