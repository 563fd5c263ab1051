#pragma once

// How a branch and bound ends: its status, and what stopped its loop
// (ConcludeSearch, branch_bound.h, sets them from the proof tree).

namespace bladepath::certify {

enum class CertifyStatus { kCertified, kTimeLimit, kNotCertifiable };
const char* CertifyStatusName(CertifyStatus s);

// What ended the search's loop before its queue closed; kNone where it
// closed (or the search did not start). The reason string says it for
// people; callers that act on it read this.
enum class SearchStop {
  kNone,
  kTimeLimit,
  kNodeLimit,
  kNewtonStepLimit,
  kStalled
};
const char* SearchStopName(SearchStop s);  // the reason string

}  // namespace bladepath::certify
