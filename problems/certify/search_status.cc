#include "problems/certify/search_status.h"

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

}  // namespace bladepath::certify
