// Geometry helpers of the Ceres backend: normalised face values, face
// assignment and the multi-start initial paths.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "problems/types.h"
#include "solvers/ceres/ceres_internal.h"
#include "solvers/search/resample.h"

namespace bladepath::ceres_backend {

NormalisedValue Normalised(const Face& face, const Vec3& p) {
  NormalisedValue v;
  const double f = face.Value(p);
  const Vec3 g = face.Gradient(p);
  const double n = g.norm();
  if (n < kMinFaceGradient) {
    v.phi = f / kMinFaceGradient;  // on an axis: deep, direction undefined
    return v;
  }
  v.phi = f / n;
  // d(F/|g|) = g/|g| - F H g / |g|^3.
  v.grad = g / n - (f / (n * n * n)) * (face.Hessian(p) * g);
  return v;
}

namespace {

std::vector<double> FaceValues(const Solid& solid, const Vec3& p) {
  std::vector<double> phi(solid.num_faces());
  for (int m = 0; m < solid.num_faces(); ++m) {
    phi[m] = SignedDistanceEstimate(solid.face(m), p);
  }
  return phi;
}

}  // namespace

std::vector<double> FaceViolations(const Solid& solid, const Vec3& p,
                                   Feasibility feasibility) {
  const std::vector<double> phi = FaceValues(solid, p);
  std::vector<double> violation(phi.size());
  for (size_t m = 0; m < phi.size(); ++m) {
    if (feasibility == Feasibility::kOutside) {
      violation[m] = std::max(0.0, phi[m]);
    } else {
      double gap = std::abs(phi[m]);
      for (size_t b = 0; b < phi.size(); ++b) {
        if (b != m) gap = std::max(gap, -phi[b]);
      }
      violation[m] = gap;
    }
  }
  return violation;
}

int AssignFace(const Solid& solid, const Vec3& p, Feasibility feasibility) {
  const std::vector<double> v = FaceViolations(solid, p, feasibility);
  return static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
}

double ViolationProxy(const Solid& solid, const Vec3& p,
                      Feasibility feasibility) {
  const std::vector<double> v = FaceViolations(solid, p, feasibility);
  return *std::min_element(v.begin(), v.end());
}

std::vector<Path> MultiStartPaths(const Problem& problem, int num_waypoints,
                                  int directions) {
  const Solid& solid = *problem.solid;
  const Path straight = search::StraightLineAt(problem, num_waypoints);
  // Candidate 0: the seed's straight line itself; the continuation pushes
  // each inside waypoint out through its nearest face (by phi). On thin
  // parts this finds basins the push-outs below miss.
  std::vector<Path> paths{straight};
  // Candidate 1: every inside waypoint moved to its nearest boundary point.
  Path nearest = straight;
  for (int i = 1; i + 1 < num_waypoints; ++i) {
    const Vec3 p = straight.row(i).transpose();
    nearest.row(i) = solid.ProjectOutside(p).transpose();
  }
  paths.push_back(nearest);
  // Candidates 2..K+1: pushed out sideways, one side of the chord each.
  Vec3 a, b;
  PerpendicularPair((problem.goal - problem.start).normalized(), &a, &b);
  const double margin = 1e-6 * problem.Size();
  for (int k = 0; k < directions; ++k) {
    const double angle = 2.0 * M_PI * k / directions;
    const Vec3 u = std::cos(angle) * a + std::sin(angle) * b;
    Path path = straight;
    bool escaped = true;
    for (int i = 1; i + 1 < num_waypoints; ++i) {
      const Vec3 p = straight.row(i).transpose();
      const double t = solid.ExitDistance(p, u);
      if (!std::isfinite(t)) {
        escaped = false;
        break;
      }
      if (t > 0.0) path.row(i) = (p + (t + margin) * u).transpose();
    }
    if (escaped) paths.push_back(path);
  }
  return paths;
}

ceres::LinearSolverType ChooseLinearSolver(const std::string& option,
                                           int num_waypoints,
                                           int dense_max_waypoints) {
  if (option == "auto") {
    return num_waypoints <= dense_max_waypoints ? ceres::DENSE_NORMAL_CHOLESKY
                                                : ceres::SPARSE_NORMAL_CHOLESKY;
  }
  if (option == "dense_qr") return ceres::DENSE_QR;
  if (option == "dense_normal_cholesky") return ceres::DENSE_NORMAL_CHOLESKY;
  if (option == "sparse_normal_cholesky") return ceres::SPARSE_NORMAL_CHOLESKY;
  throw InputError("ceres.linear_solver",
                   "unknown value '" + option +
                       "'; expected one of auto, dense_qr, "
                       "dense_normal_cholesky, sparse_normal_cholesky");
}

SolveStatus MapTermination(ceres::TerminationType type, bool time_exhausted) {
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::USER_SUCCESS:
      return SolveStatus::kConverged;
    case ceres::NO_CONVERGENCE:
      return time_exhausted ? SolveStatus::kTimeLimit
                            : SolveStatus::kIterationLimit;
    case ceres::FAILURE:
    case ceres::USER_FAILURE:
      return SolveStatus::kNumericalError;
  }
  return SolveStatus::kNumericalError;
}

}  // namespace bladepath::ceres_backend
