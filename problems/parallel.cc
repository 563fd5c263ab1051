#include "problems/parallel.h"

#include <cstdlib>
#include <string>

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

}  // namespace bladepath
