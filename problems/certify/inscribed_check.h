#pragma once

// Containment of an inscribed solid S' in an elliptic cone S, proven for the
// stored doubles (docs/certify/inscribed.md). Shared by the builder
// (inscribed_cone.h) and the certificate checker (check.h).
#include <string>
#include <vector>

#include "problems/face.h"

namespace bladepath::certify {

// S' = { p : F_m(p) > 0 for every face }. Every face but the last two is a
// *section face*: homogeneous in (x, y, w), w = apex_z - z (degree 2 with
// A_xy = 0, A_xx <= 0, A_yy <= 0; or degree 1), its coefficients exactly
// the expansion of that form. The last two are the cone's caps, bit for bit.
// `level` T is the bound the check proves for the cone's section quadratic
// on the section faces' region at w = 1.
struct InscribedSolid {
  double apex_z = 0.0;
  double level = 0.0;
  std::vector<QuadricCoefficients> faces;
  std::vector<std::string> names;
};

// True if every point of S' lies in S, where S is `cone`: three faces as
// MakeEllipticCone stores them (side q(z) - alpha x^2 - beta y^2 with
// alpha, beta > 0 and no other terms; bottom z - z_min; top z_max - z).
// Proven in floating point with outward rounding:
//  1. each section face's coefficients are exactly homogeneous about
//     apex_z (error-free products), and apex_z > z_max, so w > 0 on S' and
//     (x, y, z) is in S' iff (x/w, y/w) is in the section region U (the
//     faces at w = 1) with z in (z_min, z_max);
//  2. U is convex (each face concave at w = 1) and contains the origin;
//     on U intersected with the box about {alpha u^2 + beta v^2 <= T}, a
//     subdivision proves alpha u^2 + beta v^2 < T; the box's boundary has
//     that quadratic >= T, so U lies inside the box;
//  3. q(z) - T (apex_z - z)^2 >= 0 on [z_min, z_max] (interval bounds).
// Then alpha x^2 + beta y^2 < T w^2 <= q(z) on S'. `max_boxes` caps the
// subdivision (false, with the reason, when exceeded).
bool CheckInscribed(const std::vector<QuadricCoefficients>& cone,
                    const InscribedSolid& inscribed, std::string* reason,
                    long max_boxes = 4000000);

// Step 3 alone: a lower bound of q(z) - T (h - z)^2 over [z_lo, z_hi]
// (rigorous; -inf where the subdivision does not settle it).
double SectionLevelMargin(const QuadricCoefficients& side, double level,
                          double apex_z, double z_lo, double z_hi);

}  // namespace bladepath::certify
