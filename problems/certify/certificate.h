#pragma once

#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "problems/certify/branch_bound.h"

namespace bladepath::certify {

inline constexpr const char* kCertificateFormat = "bladepath-certificate";
inline constexpr int kCertificateVersion = 3;

// What `bladepath certify` reports: the branch and bound's result, the
// method that produced it and its certificate (null if none).
struct CertifyResult : BranchBoundResult {
  std::string method;
  nlohmann::json certificate;
  // The inscribed solid's proven bound where it ran (inscribed_cone.h),
  // else -inf; lower_bound is the larger of it and the direct search's.
  double inscribed_lower_bound = -std::numeric_limits<double>::infinity();
};

// The share of max_time_s an elliptic cone's inscribed solids get where the
// direct search ends at its time limit (the direct search gets the rest),
// and the solids tried in turn: one arc per side cut off by chords at
// these angles (each certifies its own optimum in 5-70 ms on the seed-1
// and seed-2 open cones; the best angle differs from cone to cone), then
// these numbers of secant arcs per side (tighter, but their searches take
// 0.4 s to over 15 s there), each with all the time left.
inline constexpr double kInscribedTimeShare = 0.25;
inline constexpr double kInscribedDeltas[] = {0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
inline constexpr int kInscribedSecantArcs[] = {8, 12, 16};

// The certificate of a branch and bound: the problem as quadrics, the proof
// tree (each branched node's children fix its waypoint to every face, or
// split it spatially in two slabs), and per leaf its assignment, its
// face and cut multipliers, shift and claimed bound.
nlohmann::json MakeCertificate(const Problem& problem,
                               const BranchBoundResult& result);

// The method for the problem: branch and bound over face assignments
// ("dual_branch_and_bound"); not_certifiable where a face is not a quadric.
// On an elliptic cone whose search ends at its time limit (or node limit),
// the same branch and bound on inscribed solids (each with its own max_nodes
// and max_newton_steps; kInscribedTimeShare of the time in all), whose best
// bound counts where it is higher ("inscribed_solid"; the certificate then
// holds the inscribed solid and its proof). Without `certificate` none is built
// (at N = 10^4, a 30 000-node tree: about an eighth of `bladepath certify`'s
// instructions).
CertifyResult Certify(const Problem& problem,
                      const BranchBoundOptions& options = {},
                      bool certificate = true);

}  // namespace bladepath::certify
