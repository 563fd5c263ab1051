#pragma once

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
};

// The certificate of a branch and bound: the problem as quadrics, the proof
// tree (each branched node's children fix its waypoint to every face, or
// split it spatially in two slabs), and per leaf its assignment, its
// face and cut multipliers, shift and claimed bound.
nlohmann::json MakeCertificate(const Problem& problem,
                               const BranchBoundResult& result);

// The method for the problem: branch and bound over face assignments
// ("dual_branch_and_bound"); not_certifiable where a face is not a quadric.
// Without `certificate` none is built (at N = 10^4, a 30 000-node tree:
// about an eighth of `bladepath certify`'s instructions).
CertifyResult Certify(const Problem& problem,
                      const BranchBoundOptions& options = {},
                      bool certificate = true);

}  // namespace bladepath::certify
