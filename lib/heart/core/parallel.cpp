#include "heart/core/parallel.h"

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <thread>
#include <vector>

namespace heart {

int thread_count() {
  static const int count = [] {
    for (const char* name : {"HEART_THREADS", "OMP_NUM_THREADS"})
      if (const char* v = std::getenv(name)) {
        const int n = std::atoi(v);
        if (n > 0) return n;
      }
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  }();
  return count;
}

void parallel_for(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body,
                  std::size_t grain) {
  const std::size_t threads = std::min<std::size_t>(
      thread_count(), std::max<std::size_t>(n / std::max<std::size_t>(grain, 1), 1));
  if (threads <= 1) {
    body(0, n);
    return;
  }
  std::vector<std::exception_ptr> errors(threads);
  auto run = [&](std::size_t t) {
    try {
      body(n * t / threads, n * (t + 1) / threads);
    } catch (...) {
      errors[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace heart
