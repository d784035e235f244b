// ParallelFor: every index once, one thread budget for nested loops, exceptions rethrown on
// the caller.
#include "poincare/analysis/parallel_for.h"

#include <atomic>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using internal::ParallelFor;

TEST(ParallelForTest, RunsEveryIndexExactlyOnce) {
  std::vector<std::atomic<int>> hits(1000);
  ParallelFor(1000, 4, [&](long long i) { ++hits[i]; });
  for (const std::atomic<int>& h : hits) EXPECT_EQ(h.load(), 1);
}

TEST(ParallelForTest, OneThreadRunsInIndexOrderOnTheCaller) {
  std::vector<long long> order;
  const std::thread::id caller = std::this_thread::get_id();
  ParallelFor(5, 1, [&](long long i) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(i);
  });
  EXPECT_EQ(order, (std::vector<long long>{0, 1, 2, 3, 4}));
}

TEST(ParallelForTest, ANestedLoopRunsOnItsWorkerSoTheBudgetIsTheOuterLoops) {
  std::mutex mutex;
  std::set<std::thread::id> threads;
  std::atomic<bool> nested_was_serial{true};
  ParallelFor(4, 2, [&](long long) {
    EXPECT_TRUE(internal::InParallelWork());
    const std::thread::id worker = std::this_thread::get_id();
    ParallelFor(8, 8, [&](long long) {
      if (std::this_thread::get_id() != worker) nested_was_serial = false;
      const std::lock_guard<std::mutex> lock(mutex);
      threads.insert(std::this_thread::get_id());
    });
  });
  EXPECT_TRUE(nested_was_serial.load());
  EXPECT_LE(threads.size(), 2u);  // the outer loop's 2 threads, never 2 x 8
  EXPECT_FALSE(internal::InParallelWork());
}

TEST(ParallelForTest, AnExceptionInAWorkerIsRethrownOnTheCaller) {
  EXPECT_THAT([] {
    ParallelFor(100, 4, [](long long i) {
      if (i == 37) throw std::logic_error("index 37 is bad");
    });
  }, poincare::testing::ThrowsWithMessage("index 37 is bad"));
  EXPECT_FALSE(internal::InParallelWork());
}

TEST(ParallelForTest, ThreadCountsAreAtLeastOneAndAtMostTheItems) {
  EXPECT_EQ(internal::ResolveThreadCount(8, 3), 3);
  EXPECT_EQ(internal::ResolveThreadCount(2, 100), 2);
  EXPECT_EQ(internal::ResolveThreadCount(4, 0), 1);
  EXPECT_GE(internal::ResolveThreadCount(0, 1000), 1);  // hardware_concurrency()
}

}  // namespace
}  // namespace poincare
