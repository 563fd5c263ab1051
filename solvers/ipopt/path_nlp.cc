#include "solvers/ipopt/path_nlp.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace bladepath::ipopt {

namespace {
// Lower-triangle offsets of a symmetric 3x3 block, in storage order.
constexpr int kLowerRow[6] = {0, 1, 1, 2, 2, 2};
constexpr int kLowerCol[6] = {0, 0, 1, 0, 1, 2};
}  // namespace

PathNlp::PathNlp(const Solid& solid, const Vec3& start, const Vec3& goal,
                 int num_waypoints, std::vector<ConstraintRow> rows,
                 constraints::ConstraintList sets)
    : solid_(&solid),
      start_(start),
      goal_(goal),
      num_waypoints_(num_waypoints),
      rows_(std::move(rows)),
      sets_(std::move(sets)) {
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
      for (int u = 0; u < span; ++u) set_nnz_ += is_free(first + u) ? 3 : 0;
    }
    num_set_rows_ += set->num_rows();
  }
  for (size_t r = 0; r < rows_.size(); ++r) {
    const ConstraintRow& row = rows_[r];
    if (row.waypoint < 1 || row.waypoint > num_waypoints_ - 2 || row.face < 0 ||
        row.face >= solid.num_faces() ||
        (r > 0 && row.waypoint < rows_[r - 1].waypoint)) {
      throw std::invalid_argument("PathNlp: bad constraint row");
    }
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
  for (size_t r = 0; r < rows_.size(); ++r) {
    g[r] = solid_->face(rows_[r].face).Value(Point(x, rows_[r].waypoint));
  }
  double* out = g + rows_.size();
  for (const auto& set : sets_) {
    for (int r = 0; r < set->num_rows(); ++r) {
      *out++ = EvaluateSetRow(*set, r, x, false).value;
    }
  }
}

void PathNlp::ConstraintBounds(double* lower, double* upper) const {
  for (size_t r = 0; r < rows_.size(); ++r) {
    switch (rows_[r].kind) {
      case ConstraintRow::Kind::kAtMost:
        lower[r] = -kInfinity;
        upper[r] = 0.0;
        break;
      case ConstraintRow::Kind::kEqual:
        lower[r] = 0.0;
        upper[r] = 0.0;
        break;
      case ConstraintRow::Kind::kAtLeast:
        lower[r] = 0.0;
        upper[r] = kInfinity;
        break;
    }
  }
  size_t k = rows_.size();
  for (const auto& set : sets_) {
    for (int r = 0; r < set->num_rows(); ++r, ++k) {
      lower[k] = set->lower(r);
      upper[k] = set->upper(r);
    }
  }
}

void PathNlp::JacobianStructure(int* rows, int* cols) const {
  for (size_t r = 0; r < rows_.size(); ++r) {
    for (int d = 0; d < 3; ++d) {
      rows[3 * r + d] = static_cast<int>(r);
      cols[3 * r + d] = 3 * (rows_[r].waypoint - 1) + d;
    }
  }
  int e = 3 * static_cast<int>(rows_.size());
  int row = static_cast<int>(rows_.size());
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
  for (size_t r = 0; r < rows_.size(); ++r) {
    const Vec3 g =
        solid_->face(rows_[r].face).Gradient(Point(x, rows_[r].waypoint));
    for (int d = 0; d < 3; ++d) values[3 * r + d] = g[d];
  }
  double* out = values + 3 * rows_.size();
  for (const auto& set : sets_) {
    for (int r = 0; r < set->num_rows(); ++r) {
      const constraints::RowEval e = EvaluateSetRow(*set, r, x, true);
      const int first = set->first_waypoint(r);
      for (int u = 0; u < set->span(); ++u) {
        if (!is_free(first + u)) continue;
        for (int d = 0; d < 3; ++d) *out++ = e.gradient[3 * u + d];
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

void PathNlp::HessianValues(const double* x, double obj_factor,
                            const double* lambda, double* values) const {
  const int num_free = num_waypoints_ - 2;
  // The sets' rows, summed into diagonal blocks diag[k] and blocks
  // sub[k] = (k + 1, k) before the face rows are added in their own order.
  std::vector<Mat3> diag;
  std::vector<Mat3> sub;
  if (!sets_.empty()) {
    diag.assign(num_free, Mat3::Zero());
    sub.assign(std::max(num_free - 1, 0), Mat3::Zero());
    const double* mult = lambda + rows_.size();
    for (const auto& set : sets_) {
      for (int r = 0; r < set->num_rows(); ++r, ++mult) {
        if (*mult == 0.0) continue;
        const constraints::RowEval e = EvaluateSetRow(*set, r, x, true);
        const int first = set->first_waypoint(r);
        for (int u = 0; u < set->span(); ++u) {
          if (!is_free(first + u)) continue;
          diag[first + u - 1] += *mult * e.hessian.block<3, 3>(3 * u, 3 * u);
          if (u == 1 && is_free(first)) {
            sub[first - 1] += *mult * e.hessian.block<3, 3>(3, 0);
          }
        }
      }
    }
  }
  const int stride = 6 + sub_nnz();
  size_t r = 0;
  for (int k = 0; k < num_free; ++k) {
    // E_l contributes 4 I on the diagonal blocks and -2 I below them.
    Mat3 block = 4.0 * obj_factor * Mat3::Identity();
    for (; r < rows_.size() && rows_[r].waypoint == k + 1; ++r) {
      if (lambda[r] == 0.0) continue;
      block += lambda[r] * solid_->face(rows_[r].face).Hessian(Point(x, k + 1));
    }
    if (!diag.empty()) block += diag[k];
    double* out = values + stride * k;
    for (int t = 0; t < 6; ++t) out[t] = block(kLowerRow[t], kLowerCol[t]);
    if (k + 1 < num_free) {
      if (!full_sub_blocks_) {
        for (int d = 0; d < 3; ++d) out[6 + d] = -2.0 * obj_factor;
      } else {
        const Mat3 below = sub[k] - 2.0 * obj_factor * Mat3::Identity();
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) out[6 + 3 * a + b] = below(a, b);
        }
      }
    }
  }
}

}  // namespace bladepath::ipopt
