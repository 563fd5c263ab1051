#include "problems/parallel.h"

#include <algorithm>
#include <condition_variable>
#include <cstdlib>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "problems/types.h"

namespace bladepath {
namespace {

int ReadWorkerThreads() {
  if (const char* env = std::getenv("BLADEPATH_THREADS")) {
    const std::string text = env;
    char* end = nullptr;
    const long n = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || n < 1 || n > 1024) {
      throw InputError("BLADEPATH_THREADS",
                       "expected a positive integer, got '" + text + "'");
    }
    return static_cast<int>(n);
  }
  const unsigned cores = std::thread::hardware_concurrency();
  return cores == 0 ? 1 : static_cast<int>(cores < 8 ? cores : 8);
}

}  // namespace

int WorkerThreads() {
  static const int threads = ReadWorkerThreads();
  return threads;
}

namespace {

void Rethrow(const std::vector<std::exception_ptr>& errors) {
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

// Threads that wait for a job, run their share of it and report back.
class Pool {
 public:
  explicit Pool(int threads) {
    for (int t = 0; t < threads; ++t) {
      try {
        threads_.emplace_back([this, t] { Loop(t + 1); });
      } catch (const std::system_error&) {
        break;  // fewer threads: their shares run on the caller
      }
    }
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  void Run(int workers, const std::function<void(int, int)>& work) {
    std::unique_lock<std::mutex> busy(run_, std::try_to_lock);
    const int pooled = std::min<int>(workers - 1, threads_.size());
    std::vector<std::exception_ptr> errors(workers);
    if (!busy.owns_lock() || pooled <= 0) {
      for (int w = 0; w < workers; ++w) {
        try {
          work(w, workers);
        } catch (...) {
          errors[w] = std::current_exception();
        }
      }
      Rethrow(errors);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      work_ = &work;
      workers_ = workers;
      errors_ = &errors;
      pending_ = pooled;
      ++generation_;
    }
    start_.notify_all();
    // The caller's shares: 0 and any beyond the pool's threads.
    for (int w = 0; w < workers; w = w == 0 ? pooled + 1 : w + 1) {
      try {
        work(w, workers);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    }
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
    work_ = nullptr;
    lock.unlock();
    Rethrow(errors);
  }

 private:
  void Loop(int share) {
    long seen = 0;
    for (;;) {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (share >= workers_) continue;  // not needed this time
      const std::function<void(int, int)>* work = work_;
      const int workers = workers_;
      std::vector<std::exception_ptr>* errors = errors_;
      lock.unlock();
      try {
        (*work)(share, workers);
      } catch (...) {
        (*errors)[share] = std::current_exception();
      }
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::mutex run_;  // one job at a time
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::vector<std::thread> threads_;
  const std::function<void(int, int)>* work_ = nullptr;
  std::vector<std::exception_ptr>* errors_ = nullptr;
  int workers_ = 0;
  int pending_ = 0;
  long generation_ = 0;
  bool stop_ = false;
};

}  // namespace

void RunPooled(int workers, const std::function<void(int, int)>& work) {
  if (workers <= 1) {
    work(0, 1);
    return;
  }
  static Pool pool(WorkerThreads() - 1);
  pool.Run(workers, work);
}

}  // namespace bladepath
