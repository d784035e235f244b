#include "poincare/analysis/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace poincare {
namespace internal {

namespace {
thread_local bool t_in_parallel_work = false;

// Marks the current thread as running parallel work for its lifetime (restoring the mark
// afterwards, so the caller's thread is unmarked again when its share is done).
class ParallelWorkScope {
 public:
  ParallelWorkScope() : previous_(t_in_parallel_work) { t_in_parallel_work = true; }
  ~ParallelWorkScope() { t_in_parallel_work = previous_; }
  ParallelWorkScope(const ParallelWorkScope&) = delete;
  ParallelWorkScope& operator=(const ParallelWorkScope&) = delete;

 private:
  bool previous_;
};
}  // namespace

int ResolveThreadCount(int requested, long long num_items) {
  long long threads = requested > 0 ? requested : std::thread::hardware_concurrency();
  threads = std::min(threads, num_items);
  return static_cast<int>(std::max(1LL, threads));
}

bool InParallelWork() { return t_in_parallel_work; }

void ParallelFor(long long n, int num_threads, const std::function<void(long long)>& work) {
  const long long threads = std::max(1LL, std::min<long long>(num_threads, n));
  if (threads == 1 || t_in_parallel_work) {
    for (long long i = 0; i < n; ++i) work(i);
    return;
  }
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::exception_ptr first_error;
  long long first_error_thread = threads;
  auto run = [&](long long t) {
    const ParallelWorkScope scope;
    try {
      for (long long i = t; i < n && !failed.load(std::memory_order_relaxed); i += threads)
        work(i);
    } catch (...) {
      failed = true;
      const std::lock_guard<std::mutex> lock(mutex);
      if (t < first_error_thread) {
        first_error_thread = t;
        first_error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(threads - 1);
  for (long long t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (std::thread& thread : pool) thread.join();
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace internal
}  // namespace poincare
