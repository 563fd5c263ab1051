#pragma once

// The user's budget of one solve, shared by every local run in it: the
// iterations summed over all runs (max_iterations) and a wall-clock deadline
// (max_time_s). Every backend and the searches above it draw on one; it is
// in the shared layer so that a solver outside solvers/ (nn_sa) can too.

#include <chrono>

#include "problems/solver.h"

namespace bladepath {

class Budget {
 public:
  using Clock = std::chrono::steady_clock;

  explicit Budget(const CommonOptions& common,
                  Clock::time_point start = Clock::now());

  bool timed() const { return timed_; }
  // Clock::time_point::max() if untimed.
  Clock::time_point deadline() const { return deadline_; }
  double Elapsed() const;
  // Seconds left; a large finite number if untimed (a library's own limit).
  double RemainingTime() const;
  bool TimeExhausted() const;
  bool IterationsExhausted() const;
  bool Exhausted() const { return TimeExhausted() || IterationsExhausted(); }
  // Iterations the next run may spend (INT_MAX if unlimited).
  int RunCap() const;
  // -1 if no iteration limit was set.
  int max_iterations() const { return max_iterations_; }

  void Add(int iterations) { used_ += iterations; }
  int used() const { return used_; }

 private:
  int max_iterations_;
  bool timed_;
  Clock::time_point start_;
  Clock::time_point deadline_;
  int used_ = 0;
};

namespace search {
// The name the searches and backends in solvers/ use.
using bladepath::Budget;
}  // namespace search

}  // namespace bladepath
