// RunPooled: RunWorkers' contract on threads kept for the process.
#include "problems/parallel.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace bladepath {
namespace {

// Each share runs once, with the worker count it was given, whether the
// pool has that many threads or not.
TEST(RunPooled, EveryShareRunsOnce) {
  for (int workers : {1, 2, 3, 9}) {
    for (int round = 0; round < 50; ++round) {
      std::vector<std::atomic<int>> runs(workers);
      for (auto& r : runs) r = 0;
      std::atomic<int> wrong_count{0};
      RunPooled(workers, [&](int w, int n) {
        ++runs[w];
        if (n != workers) ++wrong_count;
      });
      for (int w = 0; w < workers; ++w) EXPECT_EQ(runs[w], 1) << w;
      EXPECT_EQ(wrong_count, 0);
    }
  }
}

// The lowest share that threw is rethrown once every share has ended.
TEST(RunPooled, RethrowsTheLowestSharesException) {
  std::atomic<int> ended{0};
  try {
    RunPooled(3, [&](int w, int) {
      ++ended;
      if (w >= 1) throw std::runtime_error("share " + std::to_string(w));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "share 1");
  }
  EXPECT_EQ(ended, 3);
  // The pool still works after it.
  std::atomic<int> after{0};
  RunPooled(2, [&](int, int) { ++after; });
  EXPECT_EQ(after, 2);
}

// A call from inside a share, or from another thread while the pool is
// busy, runs its shares one after another instead of waiting for the pool.
TEST(RunPooled, NestedAndConcurrentCallsDoNotWait) {
  std::atomic<int> inner{0};
  RunPooled(2, [&](int, int) { RunPooled(3, [&](int, int) { ++inner; }); });
  EXPECT_EQ(inner, 6);
  std::atomic<int> total{0};
  std::vector<std::thread> callers;
  for (int t = 0; t < 4; ++t) {
    callers.emplace_back([&] {
      for (int k = 0; k < 100; ++k) {
        RunPooled(2, [&](int, int) { ++total; });
      }
    });
  }
  for (std::thread& c : callers) c.join();
  EXPECT_EQ(total, 800);
}

}  // namespace
}  // namespace bladepath
