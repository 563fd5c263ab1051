#include "problems/certify/polish.h"

#include <cmath>
#include <vector>

#include "problems/certify/banded_lu.h"
#include "problems/certify/branch_bound.h"
#include "problems/metrics.h"
#include "problems/solid.h"

namespace bladepath::certify {
namespace {

constexpr int kMaxSteps = 12;

// The face each free waypoint keeps in the next step (-1: free): the one
// it kept so far, or one it lies on.
std::vector<int> ActiveFaces(const Problem& problem, const Path& x,
                             const std::vector<int>& released,
                             const std::vector<int>& kept) {
  const Solid& solid = *problem.solid;
  const bool outside = problem.feasibility == Feasibility::kOutside;
  const double near = 1e-7 * problem.Size();
  const int m = static_cast<int>(x.rows()) - 2;
  std::vector<int> active(m, -1);
  for (int i = 0; i < m; ++i) {
    const Vec3 p = x.row(i + 1).transpose();
    if (!outside) {
      active[i] = solid.NearestFace(p);
      continue;
    }
    if (released[i]) continue;
    if (kept[i] >= 0) {
      active[i] = kept[i];
      continue;
    }
    double best = near;
    for (int f = 0; f < solid.num_faces(); ++f) {
      const double d = std::abs(SignedDistanceEstimate(solid.face(f), p));
      if (d <= best) {
        best = d;
        active[i] = f;
      }
    }
  }
  return active;
}

}  // namespace

bool PolishPath(const Problem& problem, const Path& path, double energy,
                Path* polished, double* polished_energy) {
  const Solid& solid = *problem.solid;
  const bool outside = problem.feasibility == Feasibility::kOutside;
  const int m = static_cast<int>(path.rows()) - 2;
  if (m < 1 || !path.allFinite()) return false;
  const double cap = 0.1 * problem.Size();
  Path x = path;
  double best = energy;
  bool found = false;
  std::vector<int> released(m, 0);
  std::vector<double> nu(m, 0.0);
  std::vector<int> active(m, -1);
  for (int step = 0; step < kMaxSteps; ++step) {
    active = ActiveFaces(problem, x, released, active);
    // Unknowns in waypoint order, dx_i then nu_i where a face holds x_i: the
    // KKT matrix is then banded, within 4 of its diagonal (a block of 3 or 4
    // and the -2 I to the next waypoint's dx).
    std::vector<int> at(m + 1, 0);
    for (int i = 0; i < m; ++i) at[i + 1] = at[i] + (active[i] >= 0 ? 4 : 3);
    const int n = at[m];
    // KKT of min E + sum nu_i F_i(x_i): [H J^T; J 0] [dx; nu] = [-grad E;
    // -F], H = 2 (L (x) I) + sum 2 nu_i A_i with the last step's nu.
    BandedLu kkt(n, 4, 4);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < m; ++i) {
      const Vec3 p = x.row(i + 1).transpose();
      const Vec3 grad_e =
          2.0 * (2.0 * p - x.row(i).transpose() - x.row(i + 2).transpose());
      Mat3 h = 4.0 * Mat3::Identity();
      const int a = at[i];
      if (active[i] >= 0) {
        const Face& face = solid.face(active[i]);
        h += nu[i] * face.Hessian(p);
        const Vec3 g = face.Gradient(p);
        for (int j = 0; j < 3; ++j) {
          kkt.Add(a + j, a + 3, g[j]);
          kkt.Add(a + 3, a + j, g[j]);
        }
        rhs[a + 3] = -face.Value(p);
      }
      for (int j = 0; j < 3; ++j) {
        rhs[a + j] = -grad_e[j];
        for (int l = 0; l < 3; ++l) kkt.Add(a + j, a + l, h(j, l));
        if (i + 1 < m) {
          kkt.Add(a + j, at[i + 1] + j, -2.0);
          kkt.Add(at[i + 1] + j, a + j, -2.0);
        }
      }
    }
    if (!kkt.Factor()) break;
    const Eigen::VectorXd sol = kkt.Solve(rhs);
    if (!sol.allFinite()) break;
    Path next = x;
    bool moved = false;
    for (int i = 0; i < m; ++i) {
      Vec3 dx = sol.segment<3>(at[i]);
      if (dx.norm() > cap) dx *= cap / dx.norm();
      moved = moved || dx.norm() > 0.0;
      next.row(i + 1) += dx.transpose();
      nu[i] = active[i] >= 0 ? sol[at[i] + 3] : 0.0;
      // A step along the linearised face ends off a curved face: back
      // onto it, so that the waypoint stays held there.
      Vec3 on;
      if (active[i] >= 0 && solid.face(active[i]).NearestSurfacePoint(
                                next.row(i + 1).transpose(), &on)) {
        next.row(i + 1) = on.transpose();
      }
      // Outside, a multiplier below 0 pulls the waypoint into the solid:
      // the face does not hold it there.
      if (outside && active[i] >= 0 && nu[i] < 0.0) {
        released[i] = 1;
        active[i] = -1;
        nu[i] = 0.0;
      }
    }
    if (!moved) break;
    Path feasible;
    double e;
    if (!MakeFeasible(problem, next, &feasible, &e)) break;
    x = feasible;
    // A step that ends at the best energy to round-off has converged: the
    // steps after it move by round-off (at N = 10^4 they did for 7 and 10
    // of the 12 steps on the root and the tip, none below the best).
    if (e >= best && e <= best * (1.0 + 1e-12)) break;
    if (e < best) {
      const bool small = e > best * (1.0 - 1e-15);
      best = e;
      *polished = feasible;
      *polished_energy = e;
      found = true;
      if (small) break;
    }
  }
  return found;
}

}  // namespace bladepath::certify
