#include "solvers/constraints/clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "problems/parallel.h"
#include "problems/robot_depth.h"

namespace bladepath::constraints {

namespace {
// Two faces' distances this close at the deepest point are an edge's tie.
constexpr double kTieDistance = 1e-6;  // m
// A sampled row inside its bound is reused while its sample point moves
// less than this fraction of its margin (clearance.h).
constexpr double kSampleReuse = 0.5;
// Ipopt's sampled row at least this fraction of the clearance deep moves
// its point to the deepest of its third of the chord, to this width of it.
constexpr double kRefineFraction = 0.5;
constexpr double kRefineWidth = 1e-11;
// Either side of a refined t, in t, for the branches of a kink there.
constexpr double kKinkStep = 1e-6;

// The t in [lo, hi] where F - c |grad F| at (1 - t) a + t b is largest
// (golden section: one maximum between samples, as a chord crossing an
// edge has), and that value, started from t0 and its value v0.
double DeepestT(const Face& f, const Vec3& a, const Vec3& b, double c,
                double lo, double hi, double t0, double v0, double* value) {
  const auto phi = [&](double t) {
    const Vec3 q = (1.0 - t) * a + t * b;
    return f.Value(q) - c * f.Gradient(q).norm();
  };
  const double lo0 = lo, hi0 = hi;
  constexpr double kGolden = 0.6180339887498949;
  double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
  double f1 = phi(x1), f2 = phi(x2);
  while (hi - lo > kRefineWidth) {
    if (f1 < f2) {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + kGolden * (hi - lo);
      f2 = phi(x2);
    } else {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - kGolden * (hi - lo);
      f1 = phi(x1);
    }
  }
  double best_t = t0, best = v0;
  if (f1 > best) best = f1, best_t = x1;
  if (f2 > best) best = f2, best_t = x2;
  // A maximum at an end of the third (the next third rises past it).
  for (const double end : {lo0, hi0}) {
    const double v = phi(end);
    if (v > best) best = v, best_t = end;
  }
  *value = best;
  return best_t;
}

// The deepest point of a chord over an edge of the loft is often where the
// in-plane nearest point jumps from one side to the other: a kink, where
// the row rises along the chord on one side (slope s_m > 0) and falls on
// the other (s_p < 0). There t* moves with the waypoints to keep the two
// branches equal, and the gradient is the tie's, (s_m G_p - s_p G_m) /
// (s_m - s_p) with G the branches' gradients at fixed t
// (ClearanceSet::EvaluateExact's for two faces).
void KinkGradient(const Face& f, const Vec3* points, double t, double c,
                  Vec6* gradient) {
  const Vec3 d = points[1] - points[0];
  const auto branch = [&](double u, double* slope) {
    const Vec3 q = (1.0 - u) * points[0] + u * points[1];
    const Vec3 g = f.Gradient(q);
    const Vec3 gq = g - c * (f.Hessian(q) * g) / g.norm();
    *slope = gq.dot(d);
    Vec6 out;
    out << (1.0 - t) * gq, t * gq;
    return out;
  };
  double sm = 0.0, sp = 0.0;
  const Vec6 gm = branch(t - kKinkStep, &sm), gp = branch(t + kKinkStep, &sp);
  if (sm > 0.0 && sp < 0.0) *gradient = (sm * gp - sp * gm) / (sm - sp);
}

}  // namespace

ClearanceSet::ClearanceSet(const Solid& solid,
                           const Eigen::Ref<const Path>& path, double clearance,
                           bool prune, const std::vector<int>* keep)
    : solid_(&solid),
      clearance_(clearance),
      exact_(AllQuadricFaces(solid)),
      screened_(!prune),
      samples_(exact_ ? 1 : 3) {
  std::vector<double> depths;
  ChooseFaces(path, &faces_, &depths);
  const bool kept = keep != nullptr && keep->size() == faces_.size();
  for (int k = 0; k < static_cast<int>(faces_.size()); ++k) {
    if (!prune || depths[k] >= kPruneFraction * clearance ||
        (kept && (*keep)[k] >= 0)) {
      rows_.push_back(k);
    }
  }
  if (screened_ && !exact_) cache_.assign(rows_.size(), SampleCache{});
}

std::vector<int> ClearanceSet::choices() const {
  std::vector<int> out(faces_.size(), -1);
  for (int k : rows_) out[k] = faces_[k];
  return out;
}

int ClearanceSet::Update(const Eigen::Ref<const Path>& path) {
  if (exact_) return 0;  // the rows find their faces themselves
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
  const int steps = std::max(static_cast<int>(path.rows()) - 1, 0);
  faces->assign(samples_ * steps, 0);
  depths->assign(samples_ * steps, 0.0);
  // Each step's choice is its own (the faces' caches are per thread), so
  // the workers give the same faces and depths as one thread.
  RunPooled(WorkersFor(steps), [&](int w, int n) {
    for (int i = w; i < steps; i += n) {
      const Vec3 a = path.row(i).transpose();
      const Vec3 b = path.row(i + 1).transpose();
      if (exact_) {
        (*faces)[i] = 1;
        (*depths)[i] = QuadricChordDepth(solid, a, b).depth;
        continue;
      }
      for (int k = 0; k < samples_; ++k) {
        const double t = kClearanceSamples[k];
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
        (*faces)[samples_ * i + k] = best;
        (*depths)[samples_ * i + k] = best_depth;
      }
    }
  });
}

RowEval ClearanceSet::EvaluateExact(const Vec3* points,
                                    bool derivatives) const {
  // Ceres's rows (screened_) stop once the bound is within the clearance:
  // the penalty and its gradient are zero there.
  const ChordDepth cd = QuadricChordDepth(
      *solid_, points[0], points[1],
      screened_ ? clearance_ : -std::numeric_limits<double>::infinity());
  RowEval e;
  e.value = cd.depth - clearance_;
  if (!derivatives || !(cd.lower > 0.0)) return e;  // outside: flat
  if (screened_ && e.value <= 0.0) return e;
  const Vec3 d = points[1] - points[0];
  const Vec3 q = points[0] + cd.t * d;
  // Each face's distance at q and its gradient, the two nearest kept.
  struct Near {
    double dist;
    Vec3 n;
  };
  Near best[2] = {{std::numeric_limits<double>::infinity(), Vec3::Zero()},
                  {std::numeric_limits<double>::infinity(), Vec3::Zero()}};
  for (int m = 0; m < solid_->num_faces(); ++m) {
    Vec3 x;
    if (!solid_->face(m).NearestSurfacePoint(q, &x)) continue;
    const Near n{(q - x).norm(), (q - x).normalized()};
    if (n.dist < best[0].dist) {
      best[1] = best[0];
      best[0] = n;
    } else if (n.dist < best[1].dist) {
      best[1] = n;
    }
  }
  const auto one_face = [&](const Vec3& n) {
    Vec6 g;
    g << (1.0 - cd.t) * n, cd.t * n;
    return g;
  };
  const double sa = best[0].n.dot(d), sb = best[1].n.dot(d);
  if (best[1].dist - best[0].dist <= kTieDistance && sa * sb < 0.0) {
    e.gradient =
        (sa * one_face(best[1].n) - sb * one_face(best[0].n)) / (sa - sb);
  } else {
    e.gradient = one_face(best[0].n);
  }
  return e;
}

RowEval ClearanceSet::Evaluate(int row, const Vec3* points,
                               bool derivatives) const {
  if (exact_) return EvaluateExact(points, derivatives);
  const int sample = rows_[row] % samples_;
  const double t0 = kClearanceSamples[sample];
  const Vec3 q0 = (1.0 - t0) * points[0] + t0 * points[1];
  const int face = faces_[rows_[row]];
  RowEval e;
  if (screened_) {
    // One row is evaluated by one thread at a time (a residual block).
    const SampleCache& c = cache_[row];
    if (c.face == face && (q0 - c.at).norm() < kSampleReuse * c.margin) {
      e.value = c.value;  // inside the bound: no gradient needed
      return e;
    }
  }
  const Face& f = solid_->face(face);
  double t = t0;
  Vec3 q = q0;
  Vec3 grad = f.Gradient(q);
  double norm = grad.norm();
  e.value = f.Value(q) - clearance_ * norm;
  const double depth = f.Value(q) / norm;  // first order
  if (!screened_ && depth >= kRefineFraction * clearance_) {
    // Near its bound the row holds the deepest point of its third of the
    // chord, not a fixed one: a chord over an edge is deepest between.
    // Ceres's penalty keeps the fixed points, with which its continuation
    // converges in fewer iterations.
    const double lo = sample / static_cast<double>(samples_);
    t = DeepestT(f, points[0], points[1], clearance_, lo, lo + 1.0 / samples_,
                 t0, e.value, &e.value);
    q = (1.0 - t) * points[0] + t * points[1];
    grad = f.Gradient(q);
    norm = grad.norm();
  }
  if (screened_) {
    // The first-order depth F / |grad F| moves about as fast as q (its
    // gradient is grad F / |grad F| to first order).
    const double margin = clearance_ - depth;
    cache_[row] = {q0, e.value, margin > 0.0 ? margin : 0.0, face};
    if (e.value <= 0.0) return e;  // zero penalty, zero gradient
  }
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
  if (t != t0) KinkGradient(f, points, t, clearance_, &e.gradient);
  return e;
}

}  // namespace bladepath::constraints
