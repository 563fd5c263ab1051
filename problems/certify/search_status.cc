#include "problems/certify/search_status.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "problems/certify/branch_bound.h"

namespace bladepath::certify {

const char* CertifyStatusName(CertifyStatus s) {
  switch (s) {
    case CertifyStatus::kCertified:
      return "certified";
    case CertifyStatus::kTimeLimit:
      return "time_limit";
    case CertifyStatus::kNotCertifiable:
      return "not_certifiable";
  }
  return "not_certifiable";
}

const char* SearchStopName(SearchStop s) {
  switch (s) {
    case SearchStop::kNone:
      return "";
    case SearchStop::kTimeLimit:
      return "time limit reached";
    case SearchStop::kNodeLimit:
      return "node limit reached";
    case SearchStop::kNewtonStepLimit:
      return "Newton step limit reached";
    case SearchStop::kStalled:
      return "stalled";
  }
  return "";
}

void ConcludeSearch(double tol, bool stuck, const std::string& stuck_reason,
                    BranchBoundResult* res) {
  res->lower_bound = std::numeric_limits<double>::infinity();
  for (const Leaf& l : res->leaves) {
    res->lower_bound = std::min(res->lower_bound, l.bound);
  }
  // A split from a ball covers the paths with E <= its energy only.
  for (const TreeNode& n : res->tree) {
    if (n.spatial && n.split.from_ball) {
      res->lower_bound = std::min(res->lower_bound, n.split.range_energy);
    }
  }
  const double gap = (res->upper_bound - res->lower_bound) / res->upper_bound;
  if (std::isfinite(res->upper_bound) && gap <= tol) {
    res->status = CertifyStatus::kCertified;
    res->reason.clear();
  } else if (res->reason.empty() && stuck) {
    res->status = CertifyStatus::kNotCertifiable;
    res->reason = stuck_reason;
  } else {
    res->status = CertifyStatus::kTimeLimit;
    if (res->reason.empty()) {
      res->reason = std::isfinite(res->upper_bound) ? "gap above the tolerance"
                                                    : "no feasible path found";
    }
  }
}

}  // namespace bladepath::certify
