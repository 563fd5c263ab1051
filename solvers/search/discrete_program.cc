#include "solvers/search/discrete_program.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define BLADEPATH_X86_DISPATCH 1
#else
#define BLADEPATH_X86_DISPATCH 0
#endif

#include "problems/metrics.h"
#include "solvers/search/moves.h"

namespace bladepath::search {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Real roots of alpha t^2 + beta t + gamma = 0, appended to *roots.
void QuadraticRoots(double alpha, double beta, double gamma,
                    std::vector<double>* roots) {
  const double scale = std::abs(alpha) + std::abs(beta) + std::abs(gamma);
  if (std::abs(alpha) <= 1e-14 * scale) {
    if (beta != 0.0) roots->push_back(-gamma / beta);
    return;
  }
  const double disc = beta * beta - 4.0 * alpha * gamma;
  if (disc < 0.0) return;
  // Stable: q = -(beta + sign(beta) sqrt(disc)) / 2, roots q/alpha, gamma/q.
  const double q = -0.5 * (beta + std::copysign(std::sqrt(disc), beta));
  roots->push_back(q / alpha);
  if (q != 0.0) roots->push_back(gamma / q);
}

// Appends the points where the line o + t w enters and leaves the solid,
// given per face m the coefficients of F_m(o + t w) = alpha t^2 + beta t +
// gamma. `roots` is scratch space.
void LineCrossings(const Solid& solid, const Vec3& o, const Vec3& w,
                   const std::vector<double>& alpha,
                   const std::vector<double>& beta,
                   const std::vector<double>& gamma, std::vector<double>* roots,
                   std::vector<Vec3>* points) {
  roots->clear();
  for (int m = 0; m < solid.num_faces(); ++m) {
    QuadraticRoots(alpha[m], beta[m], gamma[m], roots);
  }
  std::sort(roots->begin(), roots->end());
  // Between consecutive roots every face keeps its sign: test midpoints.
  bool was_inside = false;
  for (size_t k = 0; k + 1 < roots->size(); ++k) {
    if ((*roots)[k + 1] - (*roots)[k] <= 0.0) continue;
    const bool inside =
        solid.Inside(o + 0.5 * ((*roots)[k] + (*roots)[k + 1]) * w);
    if (inside != was_inside) points->push_back(o + (*roots)[k] * w);
    was_inside = inside;
  }
  if (was_inside && !roots->empty()) {
    points->push_back(o + roots->back() * w);
  }
}

}  // namespace

std::vector<Vec3> SampleBoundary(const Problem& problem, int num_waypoints,
                                 const DiscreteStartSettings& s) {
  const Solid& solid = *problem.solid;
  const Vec3 chord = problem.goal - problem.start;
  const double length = chord.norm();
  std::vector<Vec3> points;
  if (length == 0.0) return points;
  const int faces = solid.num_faces();
  std::vector<const QuadricCoefficients*> quadric(faces);
  for (int m = 0; m < faces; ++m) {
    quadric[m] = solid.face(m).quadric();
    if (quadric[m] == nullptr) return points;
  }
  const Vec3 e = chord / length;
  Vec3 u, v;
  PerpendicularPair(e, &u, &v);
  // The directions and each face's w^T A w and b . w are the same in every
  // plane; A o and F(o) are the same for every line of a plane.
  std::vector<Vec3> direction(s.directions);
  std::vector<std::vector<double>> alpha(s.directions,
                                         std::vector<double>(faces));
  std::vector<std::vector<double>> b_dot_w = alpha;
  for (int k = 0; k < s.directions; ++k) {
    const double angle = M_PI * k / s.directions;
    direction[k] = std::cos(angle) * u + std::sin(angle) * v;
    for (int m = 0; m < faces; ++m) {
      alpha[k][m] = direction[k].dot(quadric[m]->A * direction[k]);
      b_dot_w[k][m] = quadric[m]->b.dot(direction[k]);
    }
  }
  const BoundingBox& box = solid.bounding_box();
  const Vec3 centre = 0.5 * (box.min + box.max);
  const int planes = std::max(2, s.lines_per_segment * (num_waypoints - 1));
  std::vector<Vec3> a_o(faces);
  std::vector<double> beta(faces), gamma(faces), roots;
  for (int j = 0; j < planes; ++j) {
    const double t = (j + 0.5) / planes;
    const Vec3 c = problem.start + t * chord;
    // Lines through the point of the plane nearest the part's centre.
    const Vec3 o = centre + (c - centre).dot(e) * e;
    for (int m = 0; m < faces; ++m) {
      a_o[m] = quadric[m]->A * o;
      gamma[m] = solid.face(m).Value(o);
    }
    for (int k = 0; k < s.directions; ++k) {
      for (int m = 0; m < faces; ++m) {
        beta[m] = 2.0 * direction[k].dot(a_o[m]) + b_dot_w[k][m];
      }
      LineCrossings(solid, o, direction[k], alpha[k], beta, gamma, &roots,
                    &points);
    }
  }
  return points;
}

namespace internal {
namespace {

int PortableLeastScore(const double* offset, const double* x, const double* y,
                       const double* z, int count, const Vec3& q,
                       double* least) {
  using Map = Eigen::Map<const Eigen::ArrayXd>;
  thread_local Eigen::ArrayXd scores;  // reused: no allocation per call
  scores.resize(count);
  scores = Map(offset, count) + Map(x, count) * q.x() + Map(y, count) * q.y() +
           Map(z, count) * q.z();
  // The minimum vectorises, a search with its index does not.
  *least = scores.minCoeff();
  return static_cast<int>(
      std::find(scores.data(), scores.data() + count, *least) - scores.data());
}

#if BLADEPATH_X86_DISPATCH
// The same sums in the same order (no fused multiply-add), so the same
// values to the bit. Two sets of four lanes keep the compare-and-blend
// chains apart; each lane keeps the first index of its least value, and
// ties between lanes go to the lower index: std::find's answer.
__attribute__((target("avx2"))) int Avx2LeastScore(
    const double* offset, const double* x, const double* y, const double* z,
    int count, const Vec3& q, double* least) {
  const __m256d qx = _mm256_set1_pd(q.x());
  const __m256d qy = _mm256_set1_pd(q.y());
  const __m256d qz = _mm256_set1_pd(q.z());
  const double inf = std::numeric_limits<double>::infinity();
  __m256d best0 = _mm256_set1_pd(inf), best1 = best0;
  // Indices as doubles: exact far beyond any candidate count.
  __m256d index0 = _mm256_setr_pd(0, 1, 2, 3),
          index1 = _mm256_setr_pd(4, 5, 6, 7);
  __m256d at0 = index0, at1 = index1;
  const __m256d eight = _mm256_set1_pd(8.0);
  int a = 0;
  for (; a + 8 <= count; a += 8) {
    __m256d s0 = _mm256_add_pd(_mm256_loadu_pd(offset + a),
                               _mm256_mul_pd(_mm256_loadu_pd(x + a), qx));
    __m256d s1 = _mm256_add_pd(_mm256_loadu_pd(offset + a + 4),
                               _mm256_mul_pd(_mm256_loadu_pd(x + a + 4), qx));
    s0 = _mm256_add_pd(s0, _mm256_mul_pd(_mm256_loadu_pd(y + a), qy));
    s1 = _mm256_add_pd(s1, _mm256_mul_pd(_mm256_loadu_pd(y + a + 4), qy));
    s0 = _mm256_add_pd(s0, _mm256_mul_pd(_mm256_loadu_pd(z + a), qz));
    s1 = _mm256_add_pd(s1, _mm256_mul_pd(_mm256_loadu_pd(z + a + 4), qz));
    const __m256d lower0 = _mm256_cmp_pd(s0, best0, _CMP_LT_OQ);
    const __m256d lower1 = _mm256_cmp_pd(s1, best1, _CMP_LT_OQ);
    best0 = _mm256_blendv_pd(best0, s0, lower0);
    best1 = _mm256_blendv_pd(best1, s1, lower1);
    at0 = _mm256_blendv_pd(at0, index0, lower0);
    at1 = _mm256_blendv_pd(at1, index1, lower1);
    index0 = _mm256_add_pd(index0, eight);
    index1 = _mm256_add_pd(index1, eight);
  }
  alignas(32) double value[8], index[8];
  _mm256_store_pd(value, best0);
  _mm256_store_pd(value + 4, best1);
  _mm256_store_pd(index, at0);
  _mm256_store_pd(index + 4, at1);
  double low = inf;
  int arg = 0;
  if (a > 0) {
    for (int l = 0; l < 8; ++l) {
      const int i = static_cast<int>(index[l]);
      if (value[l] < low || (value[l] == low && i < arg)) {
        low = value[l];
        arg = i;
      }
    }
  }
  for (; a < count; ++a) {
    const double s = offset[a] + x[a] * q.x() + y[a] * q.y() + z[a] * q.z();
    if (s < low || a == 0) {
      low = s;
      arg = a;
    }
  }
  *least = low;
  return arg;
}
#endif

}  // namespace

bool VectorisedLeastScore() {
#if BLADEPATH_X86_DISPATCH
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2;
#else
  return false;
#endif
}

int LeastScore(const double* offset, const double* x, const double* y,
               const double* z, int count, const Vec3& q, double* least,
               bool portable) {
#if BLADEPATH_X86_DISPATCH
  if (!portable && VectorisedLeastScore()) {
    return Avx2LeastScore(offset, x, y, z, count, q, least);
  }
#endif
  return PortableLeastScore(offset, x, y, z, count, q, least);
}

}  // namespace internal

namespace {

// Viterbi from chain[0] (one point) over the layers of `chain`: cost[k][b]
// is the least energy of a path from chain[0] to candidate b of chain[k],
// from[k][b] its candidate in chain[k - 1]. A candidate whose cost plus the
// least cost of reaching `far` in the n - k segments left, |far - q|^2 /
// (n - k), exceeds `limit` is dropped before the next layer looks at it. The
// inner minimum is min_a (c_a + |p_a|^2 - 2 p_a . q) + |q|^2: one vectorised
// pass per candidate, internal::LeastScore (the final energy is recomputed
// exactly from the path).
struct Sweep {
  std::vector<std::vector<double>> cost;
  std::vector<std::vector<int>> from;
  std::vector<std::vector<int>> alive;
};

Sweep SweepLayers(const std::vector<const std::vector<Vec3>*>& chain, int n,
                  const Vec3& far, double limit) {
  const int layers = static_cast<int>(chain.size());
  Sweep out;
  out.cost.resize(layers);
  out.from.resize(layers);
  out.alive.resize(layers);
  out.cost[0] = {0.0};
  out.alive[0] = {0};
  Eigen::ArrayXd xs, ys, zs, offset;
  for (int k = 1; k < layers; ++k) {
    const std::vector<Vec3>& prev = *chain[k - 1];
    const std::vector<Vec3>& here = *chain[k];
    const std::vector<int>& live = out.alive[k - 1];
    const int k_live = static_cast<int>(live.size());
    xs.resize(k_live);
    ys.resize(k_live);
    zs.resize(k_live);
    offset.resize(k_live);
    for (int a = 0; a < k_live; ++a) {
      const Vec3& p = prev[live[a]];
      xs[a] = -2.0 * p.x();
      ys[a] = -2.0 * p.y();
      zs[a] = -2.0 * p.z();
      offset[a] = out.cost[k - 1][live[a]] + p.squaredNorm();
    }
    out.cost[k].assign(here.size(), kInf);
    out.from[k].assign(here.size(), -1);
    for (size_t b = 0; b < here.size(); ++b) {
      const Vec3& q = here[b];
      double low = 0.0;
      const int arg = internal::LeastScore(offset.data(), xs.data(), ys.data(),
                                           zs.data(), k_live, q, &low);
      const double best = low + q.squaredNorm();
      out.cost[k][b] = best;
      out.from[k][b] = live[arg];
      // (No segment left only at n = 1, where the sweep ends on `far`.)
      const double to_go = k < n ? (far - q).squaredNorm() / (n - k) : 0.0;
      if (best + to_go <= limit) {
        out.alive[k].push_back(static_cast<int>(b));
      }
    }
    if (out.alive[k].empty()) break;  // nothing within the bound
  }
  return out;
}

// The coarse path as found, and resampled to the problem's N.
void FinishPath(const Problem& problem, Path coarse, DiscreteStart* result) {
  DiscreteStart& out = *result;
  const int n = static_cast<int>(coarse.rows()) - 1;
  const int fine = problem.num_waypoints;
  out.run = true;
  out.coarse = std::move(coarse);
  out.energy = PathEnergy(out.coarse);
  // To N: linear in the index, then every point that must move onto its
  // nearest boundary point (inside ones; all of them for on_surface).
  out.path.resize(fine, 3);
  for (int i = 0; i < fine; ++i) {
    const double t = static_cast<double>(i) * n / (fine - 1);
    const int j = std::min(static_cast<int>(t), n - 1);
    const double f = t - j;
    out.path.row(i) = (1.0 - f) * out.coarse.row(j) + f * out.coarse.row(j + 1);
    const Vec3 p = out.path.row(i).transpose();
    const bool move = problem.feasibility == Feasibility::kOnSurface
                          ? f != 0.0
                          : problem.solid->Inside(p);
    Vec3 q;
    if (i > 0 && i + 1 < fine && move &&
        problem.solid->NearestBoundaryPoint(p, &q)) {
      out.path.row(i) = q.transpose();
    }
  }
  out.path.row(0) = problem.start.transpose();
  out.path.row(fine - 1) = problem.goal.transpose();
}

}  // namespace

std::vector<DiscreteStart> DiscretePaths(const Problem& problem,
                                         const DiscreteStartSettings& s,
                                         double bound) {
  DiscreteStart out;
  std::vector<DiscreteStart> none = {out};
  const int fine = problem.num_waypoints;
  if (fine < 3 || fine > s.max_waypoints) return none;
  const int n_points = std::min(fine, s.coarse_waypoints);
  out.waypoints = n_points;
  none[0] = out;
  const std::vector<Vec3> samples = SampleBoundary(problem, n_points, s);
  if (samples.empty()) return none;
  out.samples = static_cast<int>(samples.size());
  const int n = n_points - 1;  // segments
  const Vec3 chord = problem.goal - problem.start;
  const double limit = bound * (1.0 + s.margin) * (fine - 1) / n;
  const double excess = limit - chord.squaredNorm() / n;

  // Candidates per waypoint: samples in its ball, its straight-line point if
  // feasible.
  std::vector<std::vector<Vec3>> layer(n_points);
  layer[0] = {problem.start};
  layer[n] = {problem.goal};
  for (int i = 1; i < n; ++i) {
    const Vec3 c = problem.start + (static_cast<double>(i) / n) * chord;
    const double r2 = std::max(0.0, excess) * i * (n - i) / n;
    for (const Vec3& p : samples) {
      if ((p - c).squaredNorm() <= r2) layer[i].push_back(p);
    }
    const bool straight_ok = problem.feasibility == Feasibility::kOutside &&
                             !problem.solid->Inside(c);
    if (straight_ok) layer[i].push_back(c);
    if (layer[i].empty()) {
      none[0] = out;
      return none;
    }
    // Thinned evenly past the cap: the cost is quadratic in it.
    const size_t size = layer[i].size();
    if (size > static_cast<size_t>(s.max_candidates)) {
      std::vector<Vec3> kept;
      for (int k = 0; k < s.max_candidates; ++k) {
        kept.push_back(layer[i][k * size / s.max_candidates]);
      }
      layer[i] = std::move(kept);
    }
    out.candidates += static_cast<int>(layer[i].size());
  }

  // The best path through each candidate of the middle layer m: a forward
  // sweep from the start to m and a backward one from the goal to m. That
  // is the best path overall and the best one "the other way round" (whose
  // middle waypoint lies on the other side of the chord) in one pass.
  const int m = n / 2;
  std::vector<const std::vector<Vec3>*> forward, backward;
  for (int i = 0; i <= m; ++i) forward.push_back(&layer[i]);
  for (int i = n; i >= m; --i) backward.push_back(&layer[i]);
  const Sweep f = SweepLayers(forward, n, problem.goal, limit);
  const Sweep b = SweepLayers(backward, n, problem.start, limit);
  std::vector<DiscreteStart> paths = {out};
  const std::vector<int>& alive_f = f.alive.back();
  const std::vector<int>& alive_b = b.alive.back();
  if (alive_f.empty() || alive_b.empty()) return paths;
  // Least energy through each middle candidate alive in both sweeps.
  std::vector<char> backward_alive(layer[m].size(), 0);
  for (const int k : alive_b) backward_alive[k] = 1;
  std::vector<double> total(layer[m].size(), kInf);
  for (const int k : alive_f) {
    if (backward_alive[k]) total[k] = f.cost.back()[k] + b.cost.back()[k];
  }
  // Least total over the candidates `keep` admits; -1 if none is within.
  const auto best_through = [&](const std::function<bool(int)>& keep) {
    int best = -1;
    for (size_t k = 0; k < total.size(); ++k) {
      if (keep(static_cast<int>(k)) && total[k] <= limit &&
          (best < 0 || total[k] < total[best])) {
        best = static_cast<int>(k);
      }
    }
    return best;
  };
  const auto path_through = [&](int k) {
    Path coarse(n_points, 3);
    int a = k;
    for (int i = m; i >= 0; --i) {  // forward part, back from m
      coarse.row(i) = layer[i][a].transpose();
      if (i > 0) a = f.from[i][a];
    }
    a = k;
    for (int j = n - m; j >= 0; --j) {  // backward part: layer n - j
      coarse.row(n - j) = layer[n - j][a].transpose();
      if (j > 0) a = b.from[j][a];
    }
    return coarse;
  };
  const int first = best_through([](int) { return true; });
  if (first < 0) return paths;
  FinishPath(problem, path_through(first), &paths[0]);
  if (n < 2) return paths;
  const Vec3 c = problem.start + (static_cast<double>(m) / n) * chord;
  const Vec3 side = layer[m][first] - c;
  const int second =
      best_through([&](int k) { return (layer[m][k] - c).dot(side) < 0.0; });
  if (second < 0) return paths;
  DiscreteStart other = out;
  FinishPath(problem, path_through(second), &other);
  paths.push_back(std::move(other));
  return paths;
}

DiscreteStart DiscretePath(const Problem& problem,
                           const DiscreteStartSettings& s, double bound) {
  return DiscretePaths(problem, s, bound).front();
}

bool IsChallenger(const Problem& problem, const DiscreteStart& d,
                  const Eigen::Ref<const Path>& incumbent) {
  if (!d.run || d.path.rows() != incumbent.rows()) return false;
  return LargestWaypointDistance(d.path, incumbent) >
         kAnotherBasinDistance * problem.Size();
}

bool IsChallenger(const Problem& problem, const DiscreteStart& d,
                  const Eigen::Ref<const Path>& incumbent,
                  const std::vector<Path>& solved) {
  if (!IsChallenger(problem, d, incumbent)) return false;
  for (const Path& p : solved) {
    if (!IsChallenger(problem, d, p)) return false;
  }
  return true;
}

}  // namespace bladepath::search
