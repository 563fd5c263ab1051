#include "problems/certify/result_bound.h"

#include <cmath>
#include <limits>

#include "problems/certify/ball.h"
#include "problems/certify/branch_bound.h"
#include "problems/certify/dual_bound.h"
#include "problems/certify/polar.h"
#include "problems/certify/polar_cases.h"
#include "problems/certify/rounding.h"
#include "problems/metrics.h"

namespace bladepath::certify {
namespace {

// |g - s|^2 / n, rounded down: E >= that for every path (Cauchy-Schwarz).
double StraightLineBound(const Problem& problem) {
  const int n = problem.num_waypoints - 1;
  const double d2 = (problem.goal - problem.start).squaredNorm();
  // Five roundings at most (differences, squares, sum, division).
  return d2 / n * (1.0 - 8.0 * kUnitRoundoff);
}

// The face each free waypoint sits on or is most outside of (an inside
// point: the face it is nearest to leaving by), and the largest first-order
// violation of a waypoint (depth inside; on_surface, distance from the
// boundary).
Assignment PathAssignment(const Problem& problem, const Path& path,
                          double* violation) {
  *violation = 0.0;
  const Solid& solid = *problem.solid;
  Assignment sigma(problem.num_waypoints - 2, 0);
  for (int i = 0; i < static_cast<int>(sigma.size()); ++i) {
    const Vec3 p = path.row(i + 1).transpose();
    double best = std::numeric_limits<double>::infinity();
    for (int m = 0; m < solid.num_faces(); ++m) {
      const double d = SignedDistanceEstimate(solid.face(m), p);
      if (d < best) {
        best = d;
        sigma[i] = m;
      }
    }
    const double v = problem.feasibility == Feasibility::kOutside
                         ? std::max(0.0, best)
                         : std::abs(best);
    *violation = std::max(*violation, v);
  }
  return sigma;
}

// The path's energy and length as computed (only to judge the quick
// bound's gap).
void PathEnergyLength(const Path& path, double* energy, double* length) {
  *energy = 0.0;
  *length = 0.0;
  for (int i = 0; i + 1 < path.rows(); ++i) {
    const double d2 = (path.row(i + 1) - path.row(i)).squaredNorm();
    *energy += d2;
    *length += std::sqrt(d2);
  }
}

// The dual bound of the path's own assignment. A stationary path's own
// multipliers (the KKT least squares) already sit at the dual optimum to
// round-off: one verification proves it, and the barrier ascent runs only
// where that bound falls short of the path's energy by more than
// kQuickGap, or where the path breaks its constraint by enough to sit
// below the optimum (energy gained by a violation v: at most about
// 4 length v). Either way the bound is VerifyBound's, sound for any
// multipliers; the choice decides only how tight it is.
constexpr double kQuickGap = 1e-12;
constexpr int kMaxNewton = 100;

// Above max_free_dual (`large`: the ascent's Newton steps cost O(N) banded
// work times up to 200 CG iterations each) the ascent is capped and stops
// at a target near the path's energy; a path that breaks its constraint by
// more than the project's tolerance gets no bound there (its energy may be
// below the optimum, and nothing near it would be tight).
SoundBound AssignmentBound(const QuadricPath& qp, const Assignment& sigma,
                           const Path& path, double violation, bool large,
                           const ResultBoundOptions& options) {
  Eigen::VectorXd kkt;
  const SoundBound quick = PathKktProof(qp, sigma, path, &kkt);
  double energy, length;
  PathEnergyLength(path, &energy, &length);
  const bool feasible = 4.0 * length * violation <= kQuickGap * energy;
  if (quick.valid && feasible && quick.bound >= energy * (1.0 - kQuickGap)) {
    return quick;
  }
  DualOptions dopt;
  if (large) {
    // The project's feasibility tolerance (1e-9 m): at N = 5000 the
    // optimum's own proof is 4.8e-12 of E below the closed form, and it
    // counts however tight it is.
    if (!(violation <= 1e-9)) {
      SoundBound none;
      none.reason = "the path is not feasible or its multipliers prove nothing";
      return none;
    }
    const double target = energy * (1.0 - options.large_gap);
    if (quick.valid && quick.bound >= target) return quick;
    dopt.stop_above = target;
    dopt.stop_if_unreachable = true;
    dopt.max_newton = options.large_newton;
  } else {
    // The ascent from these multipliers reaches its round-off floor within
    // about 80 steps on the parts; where it then stalls, the rest of its
    // default 400 adds nothing.
    dopt.max_newton = kMaxNewton;
  }
  // Above max_free_dual from the multipliers that verified (the floored ones
  // taken as 0 where those did).
  const DualResult dual = MaximiseDual(
      qp, sigma, large ? kkt : KktMultipliers(qp, sigma, path), dopt);
  if (quick.valid && !(dual.sound.valid && dual.sound.bound > quick.bound)) {
    return quick;
  }
  return dual.sound;
}

// The polar bound by cases (polar_cases.h) where the problem has a
// circular cylinder, with the balls at the polar bound's energy; else
// -inf. O(N) where no ball reaches another face, no factorisation.
double CasesPolarBound(const QuadricPath& qp) {
  const int face = CircularCylinderFace(qp);
  if (face < 0) return -std::numeric_limits<double>::infinity();
  PolarCases cases(qp, face);
  return cases.Bound(Assignment(qp.num_free, -1), cases.polar());
}

}  // namespace

ResultBound BoundFromPath(const Problem& problem, const Path& path,
                          const ResultBoundOptions& options) {
  ResultBound out;
  out.method = "straight_line";
  out.lower_bound = StraightLineBound(problem);
  const int num_free = problem.num_waypoints - 2;
  QuadricPath qp;
  if (num_free < 1 || !path.allFinite() ||
      path.rows() != problem.num_waypoints) {
    out.reason = "no free waypoint or no finite path";
    return out;
  }
  if (!ToQuadricPath(problem, &qp, &out.reason)) return out;
  // Above max_free_dual the ascent is capped and stops at a target.
  const bool large = num_free > options.max_free_dual;
  double violation;
  const Assignment sigma = PathAssignment(problem, path, &violation);
  const SoundBound sound =
      AssignmentBound(qp, sigma, path, violation, large, options);
  // Where the path's own dual leaves a gap (a wrap of pi, a path short of
  // the optimum), the polar bound on a circular cylinder may close it.
  const auto polar_better = [&](double than) {
    const double polar = CasesPolarBound(qp);
    if (!(polar > than)) return false;
    out.lower_bound = polar;
    out.method = "polar";
    out.reason.clear();
    return true;
  };
  const double energy = PathEnergy(path);
  if (large && !sound.valid) {
    if (polar_better(out.lower_bound)) return out;
    out.reason = "more than " + std::to_string(options.max_free_dual) +
                 " free waypoints, and neither the path's own multipliers "
                 "nor the capped ascent gave a proof";
    return out;
  }
  out.nodes = 1;
  if (sound.valid) {
    // Every other assignment moves some waypoint i onto another face m; if
    // each such (i, m) is excluded at energy D, the optimum is >= D.
    const double d = sound.bound;
    if (d > out.lower_bound && BallExcludesOtherFaces(qp, sigma, d)) {
      if (d < (1.0 - 1e-12) * energy && polar_better(d)) return out;
      out.lower_bound = d;
      out.method = "assignment_dual";
      out.reason.clear();
      return out;
    }
    out.reason = "another face is within reach of the path's own";
  } else {
    out.reason = "the path's own assignment gave no proof: " + sound.reason;
  }
  if (polar_better(out.lower_bound) &&
      out.lower_bound >= (1.0 - kSettledGap) * energy) {
    return out;
  }
  if (num_free > options.max_free_branch) return out;
  BranchBoundOptions bb;
  bb.tol = kSettledGap;
  bb.polish = false;  // only the lower bound is reported
  bb.max_time_s = std::numeric_limits<double>::infinity();
  bb.max_nodes = options.max_nodes;
  bb.incumbent = path;
  const BranchBoundResult r = BranchAndBound(problem, bb);
  out.nodes += r.nodes;
  if (r.lower_bound > out.lower_bound) {
    out.lower_bound = r.lower_bound;
    out.method = "branch_and_bound";
    out.reason = r.status == CertifyStatus::kCertified ? "" : r.reason;
  }
  return out;
}

}  // namespace bladepath::certify
