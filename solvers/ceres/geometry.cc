// Geometry helpers of the Ceres backend: face violations and face
// assignment (its multi-start paths are search::PushOutPaths).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "problems/types.h"
#include "solvers/ceres/ceres_internal.h"

namespace bladepath::ceres_backend {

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
