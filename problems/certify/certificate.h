#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "problems/certify/branch_bound.h"

namespace bladepath::certify {

inline constexpr const char* kCertificateFormat = "bladepath-certificate";
inline constexpr int kCertificateVersion = 5;

// What `bladepath certify` reports: the branch and bound's result, the
// method that produced it and its certificate (null if none).
struct CertifyResult : BranchBoundResult {
  std::string method;
  nlohmann::json certificate;
  // The inscribed solid's proven bound where it ran (inscribed_cone.h),
  // else -inf; lower_bound is the larger of it and the direct search's.
  double inscribed_lower_bound = -std::numeric_limits<double>::infinity();
};

// On an elliptic cone the direct search stalls (BranchBoundOptions) where
// its gap is still above a rule's gap after its share of max_time_s, and the
// inscribed solids get the time left. On cross-check seeds 1-12 at 10 s,
// the cones the direct search certifies late (3-10 s) are within 1e-2 at a
// quarter of the time and within 2.0e-3 at half of it; of those it
// leaves open, 36 are above 1e-2 at a quarter and 20 others at 1.4e-3 to
// 8.7e-3 at half. The solids tried in turn: one arc per side cut off by
// chords at these angles (each certifies its own optimum in 5-70 ms on the
// seed-1 and seed-2 open cones; the best angle differs from cone to cone),
// then secant arcs (tighter, their searches 0.1 s to over 6 s on the open
// cones of seeds 1-12).
inline constexpr BranchBoundOptions::StallRule kInscribedStall[] = {
    {0.25, 1e-2}, {0.5, 3e-3}};
inline constexpr double kInscribedDeltas[] = {0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
// The secant-arc solids after those, each with all the time left, in order
// of their face count (a search that ends at its time limit proves little
// more than its root, so the cheaper solids come first): arcs per side, and
// pieces > 0 splits the spans near the incumbent (BuildRefinedArcs).
struct InscribedArcKind {
  int arcs;
  int pieces;
};
inline constexpr InscribedArcKind kInscribedArcKinds[] = {
    {8, 0}, {8, 2}, {12, 0}, {16, 0}, {8, 4}};

// The certificate of a branch and bound: the problem as quadrics, the proof
// tree (each branched node's children fix its waypoint to every face, or
// split it spatially in two slabs), and per leaf its assignment, its
// face and cut multipliers, shift and claimed bound.
nlohmann::json MakeCertificate(const Problem& problem,
                               const BranchBoundResult& result);

// The method for the problem: branch and bound over face assignments
// ("dual_branch_and_bound"); not_certifiable where a face is not a quadric.
// On an elliptic cone whose search stalls or ends at its node limit,
// the same branch and bound on inscribed solids (each with its own max_nodes
// and max_newton_steps; the time the stalled search leaves), whose best
// bound counts where it is higher ("inscribed_solid"; the certificate then
// holds the inscribed solid and its proof). Without `certificate` none is built
// (at N = 10^4, a 30 000-node tree: about an eighth of `bladepath certify`'s
// instructions).
CertifyResult Certify(const Problem& problem,
                      const BranchBoundOptions& options = {},
                      bool certificate = true);

}  // namespace bladepath::certify
