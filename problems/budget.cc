#include "problems/budget.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bladepath {

namespace {
// What RemainingTime reports without a deadline: finite, since libraries
// take it as their own time limit.
constexpr double kUntimedSeconds = 1e9;
}  // namespace

Budget::Budget(const CommonOptions& common, Clock::time_point start)
    : max_iterations_(common.max_iterations),
      timed_(std::isfinite(common.max_time_s)),
      start_(start),
      deadline_(Clock::time_point::max()) {
  if (timed_) {
    deadline_ =
        start +
        std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(std::max(0.0, common.max_time_s)));
  }
}

double Budget::Elapsed() const {
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

double Budget::RemainingTime() const {
  if (!timed_) return kUntimedSeconds;
  return std::max(
      0.0, std::chrono::duration<double>(deadline_ - Clock::now()).count());
}

bool Budget::TimeExhausted() const {
  return timed_ && Clock::now() >= deadline_;
}

bool Budget::IterationsExhausted() const {
  return max_iterations_ >= 0 && used_ >= max_iterations_;
}

int Budget::RunCap() const {
  return max_iterations_ < 0 ? std::numeric_limits<int>::max()
                             : max_iterations_ - used_;
}

}  // namespace bladepath
