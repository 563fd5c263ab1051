#pragma once

#include <Eigen/Core>
#include <vector>

#include "problems/certify/block_tridiag.h"
#include "problems/certify/dual_bound.h"
#include "problems/certify/dual_terms.h"

namespace bladepath::certify::internal {

// Above this many rows the barrier ascent's Newton step is matrix-free
// (MatrixFreeStep): the dense step stores k^2 blocks of H^-1 and walks
// each of k columns over all m waypoints.
constexpr int kMatrixFreeRows = 400;

// The barrier ascent's gradient and an approximate Newton step over the
// rows' multipliers, solving N step = grad by Jacobi-preconditioned
// conjugate gradients, N = G^T H^-1 G + 4t [tr(X_ab A_b X_ba A_a)] +
// diag(t / lambda^2) + ridge (X = H^-1). N's products need only banded
// work: H^-1 G v is one solve with `chol`, and the log-det term's product
// is the directional derivative of H^-1's diagonal blocks, by the
// forward-mode derivative of Meurant's Schur-complement sweeps. CG from 0
// gives grad . step > 0 at any iteration count, so the step ascends even
// where it stops early. `diag` are H's diagonal blocks, `x` its minimiser.
void MatrixFreeStep(const QuadricPath& qp, const Terms& terms,
                    const Eigen::VectorXd& lambda, double t,
                    const std::vector<Mat3>& diag,
                    const BlockTridiagCholesky& chol, const BlockVector& x,
                    Eigen::VectorXd* grad, Eigen::VectorXd* step);

}  // namespace bladepath::certify::internal
