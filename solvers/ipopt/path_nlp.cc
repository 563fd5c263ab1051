#include "solvers/ipopt/path_nlp.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "problems/parallel.h"
#include "solvers/constraints/robot_sets.h"

namespace bladepath::ipopt {

namespace {
// Lower-triangle offsets of a symmetric 3x3 block, in storage order.
constexpr int kLowerRow[6] = {0, 1, 1, 2, 2, 2};
constexpr int kLowerCol[6] = {0, 0, 1, 0, 1, 2};
}  // namespace

PathNlp::PathNlp(const Vec3& start, const Vec3& goal, int num_waypoints,
                 constraints::ConstraintList sets, bool workers)
    : start_(start),
      goal_(goal),
      num_waypoints_(num_waypoints),
      sets_(std::move(sets)),
      workers_(workers) {
  if (num_waypoints_ < 3) throw std::invalid_argument("PathNlp: N < 3");
  for (const auto& set : sets_) {
    const int span = set->span();
    if (span < 1 || span > 2) throw std::invalid_argument("PathNlp: span");
    if (span == 2) full_sub_blocks_ = true;
    for (int r = 0; r < set->num_rows(); ++r) {
      const int first = set->first_waypoint(r);
      if (first < 0 || first + span > num_waypoints_) {
        throw std::invalid_argument("PathNlp: bad constraint set row");
      }
      for (int u = 0; u < span; ++u) nnz_ += is_free(first + u) ? 3 : 0;
      index_.push_back({set.get(), r});
    }
    num_rows_ += set->num_rows();
  }
  rows_.resize(num_rows_);
}

void PathNlp::EvaluateRows(const double* x, bool derivatives,
                           const double* lambda) const {
  const auto wanted = [&](int k) {
    return lambda == nullptr ||
           (index_[k].first->has_hessian() && lambda[k] != 0.0);
  };
  const auto run = [&](int w, int n) {
    for (int k = 0; k < num_rows_; ++k) {
      const auto& [set, r] = index_[k];
      if (!wanted(k) ||
          (n > 1 && constraints::RowWorker(set->first_waypoint(r), n) != w)) {
        continue;
      }
      rows_[k] = EvaluateSetRow(*set, r, x, derivatives);
    }
  };
  if (workers_) {
    RunPooled(WorkersFor(num_rows_), run);
  } else {
    run(0, 1);
  }
}

Vec3 PathNlp::Point(const double* x, int i) const {
  if (i == 0) return start_;
  if (i == num_waypoints_ - 1) return goal_;
  return Vec3(x[3 * (i - 1)], x[3 * (i - 1) + 1], x[3 * (i - 1) + 2]);
}

constraints::RowEval PathNlp::EvaluateSetRow(
    const constraints::ConstraintSet& set, int row, const double* x,
    bool derivatives) const {
  const int first = set.first_waypoint(row);
  Vec3 points[2];
  for (int u = 0; u < set.span(); ++u) points[u] = Point(x, first + u);
  return set.Evaluate(row, points, derivatives);
}

double PathNlp::Objective(const double* x) const {
  double energy = 0.0;
  Vec3 previous = start_;
  for (int i = 1; i < num_waypoints_; ++i) {
    const Vec3 current = Point(x, i);
    energy += (current - previous).squaredNorm();
    previous = current;
  }
  return energy;
}

void PathNlp::Gradient(const double* x, double* grad) const {
  for (int i = 1; i <= num_waypoints_ - 2; ++i) {
    const Vec3 g =
        2.0 * (2.0 * Point(x, i) - Point(x, i - 1) - Point(x, i + 1));
    for (int d = 0; d < 3; ++d) grad[3 * (i - 1) + d] = g[d];
  }
}

void PathNlp::Constraints(const double* x, double* g) const {
  EvaluateRows(x, false, nullptr);
  for (int k = 0; k < num_rows_; ++k) g[k] = rows_[k].value;
}

void PathNlp::ConstraintBounds(double* lower, double* upper) const {
  for (const auto& set : sets_) {
    for (int r = 0; r < set->num_rows(); ++r) {
      *lower++ = set->lower(r);
      *upper++ = set->upper(r);
    }
  }
}

void PathNlp::JacobianStructure(int* rows, int* cols) const {
  int e = 0;
  int row = 0;
  for (const auto& set : sets_) {
    for (int r = 0; r < set->num_rows(); ++r, ++row) {
      const int first = set->first_waypoint(r);
      for (int u = 0; u < set->span(); ++u) {
        if (!is_free(first + u)) continue;
        for (int d = 0; d < 3; ++d, ++e) {
          rows[e] = row;
          cols[e] = 3 * (first + u - 1) + d;
        }
      }
    }
  }
}

void PathNlp::JacobianValues(const double* x, double* values) const {
  EvaluateRows(x, true, nullptr);
  const constraints::RowEval* row = rows_.data();
  for (const auto& set : sets_) {
    for (int r = 0; r < set->num_rows(); ++r) {
      const constraints::RowEval& e = *row++;
      const int first = set->first_waypoint(r);
      for (int u = 0; u < set->span(); ++u) {
        if (!is_free(first + u)) continue;
        for (int d = 0; d < 3; ++d) *values++ = e.gradient[3 * u + d];
      }
    }
  }
}

// Entries: for free waypoint k (0-based), its 6 diagonal-block entries at
// (6 + sub) k, then (k < last) its sub-diagonal entries (k+1, k): the
// block's diagonal (sub = 3), or the whole block row by row (sub = 9).
void PathNlp::HessianStructure(int* rows, int* cols) const {
  const int num_free = num_waypoints_ - 2;
  int e = 0;
  for (int k = 0; k < num_free; ++k) {
    for (int t = 0; t < 6; ++t, ++e) {
      rows[e] = 3 * k + kLowerRow[t];
      cols[e] = 3 * k + kLowerCol[t];
    }
    if (k + 1 < num_free) {
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          if (!full_sub_blocks_ && a != b) continue;
          rows[e] = 3 * (k + 1) + a;
          cols[e] = 3 * k + b;
          ++e;
        }
      }
    }
  }
}

void PathNlp::AddSetHessian(const constraints::ConstraintSet& set,
                            const constraints::RowEval* rows,
                            const double* lambda, std::vector<Mat3>* diag,
                            std::vector<Mat3>* sub) const {
  if (!set.has_hessian()) return;
  for (int r = 0; r < set.num_rows(); ++r) {
    if (lambda[r] == 0.0) continue;
    const constraints::RowEval& e = rows[r];
    const int first = set.first_waypoint(r);
    for (int u = 0; u < set.span(); ++u) {
      if (!is_free(first + u)) continue;
      (*diag)[first + u - 1] += lambda[r] * e.hessian.block<3, 3>(3 * u, 3 * u);
      if (u == 1 && is_free(first)) {
        (*sub)[first - 1] += lambda[r] * e.hessian.block<3, 3>(3, 0);
      }
    }
  }
}

void PathNlp::HessianValues(const double* x, double obj_factor,
                            const double* lambda, double* values) const {
  const int num_free = num_waypoints_ - 2;
  const int num_sub = std::max(num_free - 1, 0);
  // E_l contributes 4 I on the diagonal blocks and -2 I below them. The
  // first set's rows add onto those in row order; the later sets are summed
  // on their own and added after (a fixed order of the floating-point sums,
  // which the committed results depend on to the last bit).
  std::vector<Mat3> diag(num_free, 4.0 * obj_factor * Mat3::Identity());
  std::vector<Mat3> sub(num_sub, -2.0 * obj_factor * Mat3::Identity());
  std::vector<Mat3> later_diag(sets_.size() > 1 ? num_free : 0, Mat3::Zero());
  std::vector<Mat3> later_sub(sets_.size() > 1 ? num_sub : 0, Mat3::Zero());
  EvaluateRows(x, true, lambda);
  const constraints::RowEval* rows = rows_.data();
  for (size_t k = 0; k < sets_.size(); ++k) {
    AddSetHessian(*sets_[k], rows, lambda, k == 0 ? &diag : &later_diag,
                  k == 0 ? &sub : &later_sub);
    lambda += sets_[k]->num_rows();
    rows += sets_[k]->num_rows();
  }
  for (size_t k = 0; k < later_diag.size(); ++k) diag[k] += later_diag[k];
  for (size_t k = 0; k < later_sub.size(); ++k) sub[k] += later_sub[k];
  const int stride = 6 + sub_nnz();
  for (int k = 0; k < num_free; ++k) {
    double* out = values + stride * k;
    for (int t = 0; t < 6; ++t) out[t] = diag[k](kLowerRow[t], kLowerCol[t]);
    if (k + 1 < num_free) {
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
          if (full_sub_blocks_) {
            out[6 + 3 * a + b] = sub[k](a, b);
          } else if (a == b) {
            out[6 + a] = sub[k](a, a);
          }
        }
      }
    }
  }
}

}  // namespace bladepath::ipopt
