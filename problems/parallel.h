#pragma once

#include <exception>
#include <functional>
#include <system_error>
#include <thread>
#include <vector>

namespace bladepath {

// Threads for work whose result does not depend on how it is split (the
// robot metrics): BLADEPATH_THREADS if set (a positive integer; anything
// else throws InputError naming it), else the machine's cores, at most 8.
int WorkerThreads();

// Workers for `items` independent pieces: WorkerThreads(), but at least 8
// items each (a thread costs about what a few footprints do), and one.
inline int WorkersFor(int items) {
  const int by_items = items / 8;
  const int threads = WorkerThreads();
  return by_items < 1 ? 1 : (by_items < threads ? by_items : threads);
}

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
  for (int w = 1; w < workers; ++w) {
    // Where no thread can be started the share is run here: every worker's
    // share is independent of the others.
    try {
      threads.emplace_back(run, w);
    } catch (const std::system_error&) {
      run(w);
    }
  }
  run(0);
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// RunWorkers on threads kept for the process (WorkerThreads() - 1 of them,
// started on first use): for work run many times a second, where starting a
// thread (about 50 us) would cost more than a share. The same contract and
// the same results; where the pool is busy (another thread's call, or a
// call from one of its own workers) the shares run one after another here.
void RunPooled(int workers, const std::function<void(int, int)>& work);

}  // namespace bladepath
