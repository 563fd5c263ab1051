#include "solvers/constraints/clearance.h"

#include <algorithm>
#include <limits>
#include <utility>

namespace bladepath::constraints {

ClearanceSet::ClearanceSet(const Solid& solid,
                           const Eigen::Ref<const Path>& path, double clearance,
                           bool prune, const std::vector<int>* keep)
    : solid_(&solid), clearance_(clearance) {
  std::vector<double> depths;
  ChooseFaces(path, &faces_, &depths);
  const bool kept = keep != nullptr && keep->size() == faces_.size();
  for (int k = 0; k < static_cast<int>(faces_.size()); ++k) {
    if (!prune || depths[k] >= kPruneFraction * clearance ||
        (kept && (*keep)[k] >= 0)) {
      rows_.push_back(k);
    }
  }
}

std::vector<int> ClearanceSet::choices() const {
  std::vector<int> out(faces_.size(), -1);
  for (int k : rows_) out[k] = faces_[k];
  return out;
}

int ClearanceSet::Update(const Eigen::Ref<const Path>& path) {
  std::vector<int> faces;
  std::vector<double> depths;
  ChooseFaces(path, &faces, &depths);
  if (faces.size() != faces_.size()) return 0;
  int changed = 0;
  for (int k : rows_) changed += faces[k] != faces_[k];
  faces_ = std::move(faces);
  return changed;
}

void ClearanceSet::ChooseFaces(const Eigen::Ref<const Path>& path,
                               std::vector<int>* faces,
                               std::vector<double>* depths) const {
  const Solid& solid = *solid_;
  const int steps = static_cast<int>(path.rows()) - 1;
  faces->clear();
  depths->clear();
  faces->reserve(kSamples * std::max(steps, 0));
  depths->reserve(kSamples * std::max(steps, 0));
  for (int i = 0; i < steps; ++i) {
    const Vec3 a = path.row(i).transpose();
    const Vec3 b = path.row(i + 1).transpose();
    for (double t : kClearanceSamples) {
      const Vec3 q = (1.0 - t) * a + t * b;
      int best = 0;
      double best_depth = std::numeric_limits<double>::infinity();
      for (int m = 0; m < solid.num_faces(); ++m) {
        const Face& f = solid.face(m);
        const double depth = f.Value(q) / f.Gradient(q).norm();
        if (depth < best_depth) {
          best_depth = depth;
          best = m;
        }
      }
      faces->push_back(best);
      depths->push_back(best_depth);
    }
  }
}

RowEval ClearanceSet::Evaluate(int row, const Vec3* points,
                               bool derivatives) const {
  const double t = kClearanceSamples[rows_[row] % kSamples];
  const Vec3 q = (1.0 - t) * points[0] + t * points[1];
  const Face& f = solid_->face(faces_[rows_[row]]);
  const Vec3 grad = f.Gradient(q);
  const double norm = grad.norm();
  RowEval e;
  e.value = f.Value(q) - clearance_ * norm;
  if (!derivatives) return e;
  const Mat3 h = f.Hessian(q);
  const Vec3 hg = h * grad;
  // d|grad F|/dq = H grad / |grad F|; its derivative, H constant:
  // (H H - (H g)(H g)^T / |g|^2) / |g|.
  const Vec3 gq = grad - clearance_ * hg / norm;
  const Mat3 hq =
      h - clearance_ * (h * h - hg * hg.transpose() / (norm * norm)) / norm;
  const double w[2] = {1.0 - t, t};
  for (int u = 0; u < 2; ++u) {
    e.gradient.segment<3>(3 * u) = w[u] * gq;
    for (int v = 0; v < 2; ++v) {
      e.hessian.block<3, 3>(3 * u, 3 * v) = w[u] * w[v] * hq;
    }
  }
  return e;
}

}  // namespace bladepath::constraints
