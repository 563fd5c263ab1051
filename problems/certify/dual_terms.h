#pragma once

// The terms of L(x, lambda) shared by the sound bound (dual_bound.cc) and
// the ascent (dual_ascent.cc): H's blocks, the right-hand side, and L and
// its gradient with rounding allowances.
#include <string>
#include <vector>

#include "problems/certify/block_tridiag.h"
#include "problems/certify/dual_bound.h"

namespace bladepath::certify::internal {

// H's off-diagonal blocks are kOff * I (exact).
inline constexpr double kOff = -2.0;

// One constraint of L: quadric q at a free waypoint, multiplied by
// lambda[index]; `nonneg` unless it is a face held on_surface (free sign).
struct Row {
  int waypoint = 0;
  int index = 0;
  bool nonneg = true;
  QuadricCoefficients q;
};

// The rows of a node: one per assigned waypoint (index = the waypoint),
// then one per cut (index m + k).
struct Terms {
  std::vector<Row> rows;
};

// False, with the reason, if a cut's quadric is not exact or out of range.
bool MakeTerms(const QuadricPath& qp, const Assignment& sigma,
               const std::vector<Cut>& cuts, Terms* terms, std::string* reason);

// H(lambda)'s diagonal blocks 4 I + sum 2 lambda_r A_r as computed and, if
// diag_abs is given, the magnitudes of their terms.
void BuildDiag(const QuadricPath& qp, const Terms& terms,
               const Eigen::VectorXd& lambda, std::vector<Mat3>* diag,
               std::vector<Mat3>* diag_abs);
// The right-hand side of grad L = 0: H x = 2 s e_0 + 2 g e_{m-1} - sum
// lambda_r b_r.
BlockVector Rhs(const QuadricPath& qp, const Terms& terms,
                const Eigen::VectorXd& lambda);
// The same into y, reusing its storage.
void RhsInto(const QuadricPath& qp, const Terms& terms,
             const Eigen::VectorXd& lambda, BlockVector* y);
// Free waypoints with the fixed ends: N x 3.
Path FullPath(const QuadricPath& qp, const BlockVector& x);
void FullPathInto(const QuadricPath& qp, const BlockVector& x, Path* p);
// L(p, lambda) as computed, and an upper bound on its rounding error.
void SoundLagrangian(const QuadricPath& qp, const Terms& terms,
                     const Eigen::VectorXd& lambda, const Path& p,
                     double* value, double* error);
// An upper bound on |grad_x L(p, lambda)|^2 over the free waypoints.
double SoundGradientSquared(const QuadricPath& qp, const Terms& terms,
                            const Eigen::VectorXd& lambda, const Path& p);
// The most rows with a nonzero multiplier at one waypoint (at least 1),
// and the cuts with one: the rounding counts depend on these only, so a
// parent's proof gives the same bound in a child, whose new row has 0.
int MaxActiveRowsAtWaypoint(const QuadricPath& qp, const Terms& terms,
                            const Eigen::VectorXd& lambda);
int ActiveCuts(const QuadricPath& qp, const Terms& terms,
               const Eigen::VectorXd& lambda);
// VerifyBound(qp, sigma, cuts, lambda) from a Cholesky of H(lambda) and
// the point x (free waypoints) the caller computed already: the same bits
// where they come from BuildDiag, Factor, RhsInto and Solve, as in the
// ascent. The proof itself builds H's blocks anew; x may be any point and
// chol only picks the first shift, so neither can make the bound unsound.
SoundBound VerifyAtMinimiser(const QuadricPath& qp, const Assignment& sigma,
                             const std::vector<Cut>& cuts,
                             const Eigen::VectorXd& lambda,
                             const BlockTridiagCholesky& chol,
                             const BlockVector& x, Path* minimiser);

// Roundings of a diagonal entry of H - shift I: a term's product, one sum
// per row and the shift.
inline int EntryRoundings(const QuadricPath& qp, const Terms& terms,
                          const Eigen::VectorXd& lambda) {
  return std::max(3, 2 + MaxActiveRowsAtWaypoint(qp, terms, lambda));
}

}  // namespace bladepath::certify::internal
