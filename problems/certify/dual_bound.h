#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "problems/certify/spatial.h"
#include "problems/face.h"
#include "problems/problem.h"

namespace bladepath::certify {

// A problem as the bounds see it: fixed ends, n - 1 free waypoints (n
// segments) and the faces' quadric coefficients as stored (exact doubles).
struct QuadricPath {
  Vec3 start = Vec3::Zero();
  Vec3 goal = Vec3::Zero();
  int num_free = 0;
  bool on_surface = false;
  std::vector<QuadricCoefficients> faces;
};

// False, with the reason, if some face is not a quadric.
bool ToQuadricPath(const Problem& problem, QuadricPath* out,
                   std::string* reason);

// A face assignment sigma: per free waypoint a face index, or -1 (no
// constraint: the relaxation). Its problem is min E subject to
// F_sigma(i)(p_i) <= 0 (outside) or = 0 (on_surface) for assigned i.
using Assignment = std::vector<int>;

// The weak-duality bound min_p L(p, lambda) at fixed multipliers, verified
// in floating point: H(lambda) >= mu I proven from a Cholesky of
// H - shift I, and min L >= L(x) - |grad L(x)|^2 / (2 mu) at the computed
// minimiser x with explicit rounding allowances.
struct SoundBound {
  bool valid = false;
  double bound = -std::numeric_limits<double>::infinity();
  double mu = 0.0;     // proven lower bound on lambda_min(H)
  double shift = 0.0;  // the shift whose Cholesky proved it
  std::string reason;  // why not valid
};

// lambda has one entry per free waypoint (0 where unassigned; >= 0 in
// mode outside). shift <= 0 chooses one (a fraction of an estimate of
// lambda_min). `minimiser`, if given, receives the full path (N x 3).
SoundBound VerifyBound(const QuadricPath& qp, const Assignment& sigma,
                       const Eigen::VectorXd& lambda, double shift = 0.0,
                       Path* minimiser = nullptr);
// With cuts (spatial.h): lambda has m + cuts.size() entries, the cuts'
// multipliers last and >= 0.
SoundBound VerifyBound(const QuadricPath& qp, const Assignment& sigma,
                       const std::vector<Cut>& cuts,
                       const Eigen::VectorXd& lambda, double shift = 0.0,
                       Path* minimiser = nullptr);

struct DualOptions {
  // Stop once the barrier's suboptimality t * nu is below this fraction of
  // the dual value.
  double rel_tol = 1e-13;
  int max_newton = 400;
  // Stop early once the dual value reaches this (the node is pruned).
  double stop_above = std::numeric_limits<double>::infinity();
  // Also stop once the barrier's gap estimate shows stop_above is out of
  // reach (the caller only needs a valid bound and a minimiser to branch).
  bool stop_if_unreachable = false;
};

struct DualResult {
  Eigen::VectorXd lambda;  // per free waypoint, then per cut
  SoundBound sound;
  Path minimiser;           // N x 3, ends included: argmin_p L(p, lambda)
  double dual_value = 0.0;  // unverified d(lambda)
  int newton_steps = 0;
};

// Maximises the concave dual over lambda by a barrier ascent (log lambda_i
// for outside, log det H for positive definiteness), from lambda0 (empty:
// small positive values), and verifies the final lambda.
DualResult MaximiseDual(const QuadricPath& qp, const Assignment& sigma,
                        const Eigen::VectorXd& lambda0,
                        const DualOptions& options = {});
// With cuts: lambda0 and the result's lambda have m + cuts.size() entries.
DualResult MaximiseDual(const QuadricPath& qp, const Assignment& sigma,
                        const std::vector<Cut>& cuts,
                        const Eigen::VectorXd& lambda0,
                        const DualOptions& options = {});

// KKT least squares per assigned waypoint of a path (N x 3):
// grad_i E + lambda_i grad F(p_i) = 0; clipped to > 0 for outside.
Eigen::VectorXd KktMultipliers(const QuadricPath& qp, const Assignment& sigma,
                               const Path& path);
// Its entry for free waypoint w on face f, in O(1).
double KktMultiplier(const QuadricPath& qp, int w, int f, const Path& path);
// KktMultiplier if p_w lies on face f (to 1e-8 of the part's size, `size`)
// and the path has the problem's waypoints; else 0 (a warm start).
double KktEstimate(const QuadricPath& qp, const Path& path, int w, int f,
                   double size);

// The proof of an assignment at a path's own multipliers (KktMultipliers):
// at the assignment's optimum they sit at the dual optimum to round-off,
// and one verification (banded, O(N)) proves what the dual ascent would.
// Outside, the multipliers at KktMultipliers' floor (1e-9, kept for the
// barrier) are also tried as 0: at large N those alone can break H > 0
// (10 000 waypoints on a thin cone's tip); they are skipped where the
// first proof is within 1e-12 of the path's energy. Returns the higher
// valid bound (or the first one's reason where neither verifies);
// `lambda`, if given, gets its multipliers.
SoundBound PathKktProof(const QuadricPath& qp, const Assignment& sigma,
                        const Path& path, Eigen::VectorXd* lambda = nullptr);

}  // namespace bladepath::certify
