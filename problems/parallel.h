#pragma once

#include <exception>
#include <thread>
#include <vector>

namespace bladepath {

// Threads for work whose result does not depend on how it is split (the
// robot metrics): BLADEPATH_THREADS if set (a positive integer; anything
// else throws InputError naming it), else the machine's cores, at most 8.
int WorkerThreads();

// Runs work(w, workers) for w in [0, workers), on that many threads (the
// caller's is worker 0), and rethrows the first exception of the lowest
// worker that threw, once all have ended.
template <typename Work>
void RunWorkers(int workers, const Work& work) {
  if (workers <= 1) {
    work(0, 1);
    return;
  }
  std::vector<std::exception_ptr> errors(workers);
  const auto run = [&](int w) {
    try {
      work(w, workers);
    } catch (...) {
      errors[w] = std::current_exception();
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(workers - 1);
  for (int w = 1; w < workers; ++w) threads.emplace_back(run, w);
  run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace bladepath
