#include "problems/certify/dual_terms.h"

#include <cmath>

#include "problems/certify/rounding.h"
#include "problems/certify/spatial.h"

namespace bladepath::certify::internal {
namespace {

// F(p) and the sum of its terms' magnitudes, term by term (each term has at
// most 2 roundings before it joins the sum of 13).
void FaceValue(const QuadricCoefficients& q, const Vec3& p, double* value,
               double* abs_sum) {
  double v = q.c;
  double a = std::abs(q.c);
  for (int j = 0; j < 3; ++j) {
    for (int k = 0; k < 3; ++k) {
      const double t = q.A(j, k) * p[j] * p[k];
      v += t;
      a += std::abs(t);
    }
    const double t = q.b[j] * p[j];
    v += t;
    a += std::abs(t);
  }
  *value = v;
  *abs_sum = a;
}

}  // namespace

bool MakeTerms(const QuadricPath& qp, const Assignment& sigma,
               const std::vector<Cut>& cuts, Terms* terms,
               std::string* reason) {
  const int m = qp.num_free;
  terms->rows.clear();
  for (int i = 0; i < m; ++i) {
    if (sigma[i] < 0) continue;
    terms->rows.push_back(Row{i, i, !qp.on_surface, qp.faces[sigma[i]]});
  }
  for (size_t k = 0; k < cuts.size(); ++k) {
    Row r{cuts[k].waypoint, m + static_cast<int>(k), true, {}};
    if (r.waypoint < 0 || r.waypoint >= m || !CutQuadric(cuts[k], &r.q)) {
      *reason = "cut " + std::to_string(k) +
                " is out of range or its quadric is not exact";
      return false;
    }
    terms->rows.push_back(r);
  }
  return true;
}

int MaxActiveRowsAtWaypoint(const QuadricPath& qp, const Terms& terms,
                            const Eigen::VectorXd& lambda) {
  std::vector<int> count(qp.num_free, 0);
  int most = 1;
  for (const Row& r : terms.rows) {
    if (lambda[r.index] != 0.0) most = std::max(most, ++count[r.waypoint]);
  }
  return most;
}

int ActiveCuts(const QuadricPath& qp, const Terms& terms,
               const Eigen::VectorXd& lambda) {
  int n = 0;
  for (const Row& r : terms.rows) {
    n += r.index >= qp.num_free && lambda[r.index] != 0.0;
  }
  return n;
}

void BuildDiag(const QuadricPath& qp, const Terms& terms,
               const Eigen::VectorXd& lambda, std::vector<Mat3>* diag,
               std::vector<Mat3>* diag_abs) {
  const int m = qp.num_free;
  diag->assign(m, 4.0 * Mat3::Identity());
  if (diag_abs) diag_abs->assign(m, 4.0 * Mat3::Identity());
  for (const Row& r : terms.rows) {
    if (lambda[r.index] == 0.0) continue;
    const Mat3& a = r.q.A;
    const double two_lambda = 2.0 * lambda[r.index];  // exact
    const int i = r.waypoint;
    for (int j = 0; j < 3; ++j) {
      for (int k = 0; k < 3; ++k) {
        const double h = two_lambda * a(j, k);
        (*diag)[i](j, k) += h;
        if (diag_abs) (*diag_abs)[i](j, k) += std::abs(h);
      }
    }
  }
}

BlockVector Rhs(const QuadricPath& qp, const Terms& terms,
                const Eigen::VectorXd& lambda) {
  BlockVector y;
  RhsInto(qp, terms, lambda, &y);
  return y;
}

void RhsInto(const QuadricPath& qp, const Terms& terms,
             const Eigen::VectorXd& lambda, BlockVector* out) {
  const int m = qp.num_free;
  BlockVector& y = *out;
  y.setZero(m, 3);
  y.row(0) += 2.0 * qp.start.transpose();
  y.row(m - 1) += 2.0 * qp.goal.transpose();
  for (const Row& r : terms.rows) {
    y.row(r.waypoint) -= lambda[r.index] * r.q.b.transpose();
  }
}

Path FullPath(const QuadricPath& qp, const BlockVector& x) {
  Path p;
  FullPathInto(qp, x, &p);
  return p;
}

void FullPathInto(const QuadricPath& qp, const BlockVector& x, Path* out) {
  Path& p = *out;
  p.resize(qp.num_free + 2, 3);
  p.row(0) = qp.start.transpose();
  p.block(1, 0, qp.num_free, 3) = x;
  p.row(qp.num_free + 1) = qp.goal.transpose();
}

void SoundLagrangian(const QuadricPath& qp, const Terms& terms,
                     const Eigen::VectorXd& lambda, const Path& p,
                     double* value, double* error) {
  const int n = qp.num_free + 1;
  double v = 0.0, a = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const double d = p(i + 1, c) - p(i, c);
      v += d * d;
      a += d * d;
    }
  }
  for (const Row& r : terms.rows) {
    const double l = lambda[r.index];
    if (l == 0.0) continue;
    double f, fa;
    FaceValue(r.q, p.row(r.waypoint + 1).transpose(), &f, &fa);
    v += l * f;
    a += std::abs(l) * fa;
  }
  // Each term passes through at most 3 products, 13 + 1 sums inside a row
  // term, and the 3n + m + c sums of the total (c cuts with a nonzero
  // multiplier): gamma_K, K = 3n + m + c + 20, of the exact magnitudes,
  // which exceed the computed ones by at most a factor 1 / (1 - gamma_K)
  // < 1.01.
  const double k = 3.0 * n + qp.num_free + ActiveCuts(qp, terms, lambda) + 20;
  *value = v;
  *error = AboveRounded(Gamma(k) * a * 1.01 + k * kUnderflowAllowance);
}

double SoundGradientSquared(const QuadricPath& qp, const Terms& terms,
                            const Eigen::VectorXd& lambda, const Path& p) {
  const int m = qp.num_free;
  // Per component: 4 x_i - 2 x_{i-1} - 2 x_{i+1} (scalings by powers of
  // two are exact), then lambda_r (b_r + 2 A_r x_i) per row.
  BlockVector v(m, 3), a(m, 3);
  for (int i = 0; i < m; ++i) {
    for (int c = 0; c < 3; ++c) {
      v(i, c) = 4.0 * p(i + 1, c) - 2.0 * p(i, c) - 2.0 * p(i + 2, c);
      a(i, c) = 4.0 * std::abs(p(i + 1, c)) + 2.0 * std::abs(p(i, c)) +
                2.0 * std::abs(p(i + 2, c));
    }
  }
  for (const Row& row : terms.rows) {
    const double l = lambda[row.index];
    if (l == 0.0) continue;
    const int i = row.waypoint;
    for (int c = 0; c < 3; ++c) {
      double r = row.q.b[c], ra = std::abs(row.q.b[c]);
      for (int k = 0; k < 3; ++k) {
        const double t = 2.0 * row.q.A(c, k) * p(i + 1, k);
        r += t;
        ra += std::abs(t);
      }
      v(i, c) += l * r;
      a(i, c) += std::abs(l) * ra;
    }
  }
  // A term passes through at most 2 products and 3 sums in r, one product
  // and the 2 + rows sums of its component: 8 + rows roundings (rows with a
  // nonzero multiplier); gamma_16 covers one row, as it did.
  const double g = Gamma(15 + MaxActiveRowsAtWaypoint(qp, terms, lambda));
  double sum = 0.0;
  for (int i = 0; i < m; ++i) {
    for (int c = 0; c < 3; ++c) {
      const double bound = AboveRounded(std::abs(v(i, c)) + g * a(i, c) * 1.01 +
                                        kUnderflowAllowance);
      sum += bound * bound;
    }
  }
  const double terms_count = 3.0 * m;
  return AboveRounded(sum * (1.0 + Gamma(terms_count + 3)));
}

}  // namespace bladepath::certify::internal
