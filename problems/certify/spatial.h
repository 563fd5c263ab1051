#pragma once

// Spatial branching (docs/certify.md): a node may confine a free waypoint
// to a slab a.p in [lo, hi]. The product constraint (a.p - lo)(a.p - hi)
// <= 0 is a quadric in p with Hessian 2 a a^T, so it joins the node's
// Lagrangian with a multiplier of its own and H stays block-tridiagonal.
#include <vector>

#include "problems/face.h"
#include "problems/types.h"

namespace bladepath::certify {

struct Cut {
  int waypoint = -1;  // free waypoint index
  Vec3 a = Vec3::Zero();
  double lo = 0.0;
  double hi = 0.0;
  // 0: the slab lo <= a.p <= hi; -1: the half-space a.p <= lo; +1: the
  // half-space a.p >= hi (the outer children of a range split, range.h).
  int side = 0;
};

// The cut's quadric: A = a a^T, b = -(lo + hi) a, c = lo hi for a slab;
// A = 0, b = a, c = -lo (side -1) or b = -a, c = hi (side +1) for a
// half-space. False unless every coefficient is the exact value (no
// rounding, no underflow): the sound bound treats the stored doubles as the
// constraint itself.
bool CutQuadric(const Cut& cut, QuadricCoefficients* q);

// a.p as a direction with components on the grid 2^-20 (|a| about 1), so
// the products of CutQuadric are exact; false if a is not usable.
bool GridDirection(const Vec3& direction, Vec3* a);

// [lo, hi] widened outwards to a grid of 2^(e - 24), 2^e >= max(|lo|,
// |hi|), and `at` rounded to the same grid; false unless lo < at < hi
// after rounding.
bool GridInterval(double* lo, double* hi, double* at);

// The diagonal blocks [H^{-1}]_ii of the block-tridiagonal H (diagonal
// blocks `diag`, off-diagonal blocks off * I), as computed (no proof rests
// on them).
std::vector<Mat3> InverseDiagonalBlocks(const std::vector<Mat3>& diag,
                                        double off);
// Where the duality gap of a node lives: with S_w = spread[w] the diagonal
// blocks of H(lambda)^{-1} (the relaxation's spread of each waypoint) and
// C_w the faces' concave curvature -sum lambda A there, per waypoint the
// largest eigenvalue of S^1/2 C S^1/2 and its direction (value 0 and a
// zero direction where none is positive). False if a block is not finite.
bool GapDirections(const std::vector<Mat3>& spread,
                   const std::vector<Mat3>& concave, std::vector<double>* value,
                   std::vector<Vec3>* direction);

struct QuadricPath;
using Assignment = std::vector<int>;

// A spatial split of one node: its children confine `waypoint` to
// a.p in [lo, at] and [at, hi]. With range_energy finite, [lo, hi] holds
// the waypoint's Cauchy-Schwarz ball at that energy (BallRange); otherwise
// the node's own cuts along a bound it already.
struct SpatialSplit {
  int waypoint = -1;
  Vec3 a = Vec3::Zero();
  double lo = 0.0, at = 0.0, hi = 0.0;
  double range_energy = 0.0;
  bool from_ball = true;
};

// The range [lo, hi] of a.p at `waypoint` that the node's slab cuts along
// a (bitwise the same direction) prove; false if there is none.
bool CutRange(const std::vector<Cut>& cuts, int waypoint, const Vec3& a,
              double* lo, double* hi);

// The split where the node's duality gap lives, at its final multipliers:
// per waypoint its gap direction (GapDirections; a cut direction within 18
// degrees reused, so its range narrows) and the waypoint of the largest
// gap value, each discounted by the ratio of its present range's
// half-width to the relaxation's reach there (the half-width of L's
// ellipsoid at `energy`) where that is below 1. Split through the relaxed
// minimiser's (N x 3) waypoint, kept in the middle 60 % of the range.
// False if no exact split is found.
bool ChooseSplit(const QuadricPath& qp, const Assignment& sigma,
                 const std::vector<Cut>& cuts, const Eigen::VectorXd& lambda,
                 const Path& minimiser, double energy, SpatialSplit* split);

// The split's interval narrowed to the node's slab cuts along its
// direction (CutRange), split at the relaxed minimiser's (N x 3) waypoint
// within its middle 60 %; false if no exact split results.
bool NarrowSplit(const std::vector<Cut>& cuts, const Path& minimiser,
                 SpatialSplit* split);

}  // namespace bladepath::certify
