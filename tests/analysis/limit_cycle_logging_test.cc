// FindLimitCycle and glog: Ceres' messages stay off stderr while a solve runs, the
// application's own glog setting is as it was when FindLimitCycle() returns (also after
// concurrent calls), and print_progress prints Ceres' iterations to stdout.
#include <string>
#include <thread>
#include <vector>

#include <glog/logging.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/analysis/limit_cycle_finder.h"
#include "ceres_failure.h"
#include "test_systems.h"

namespace poincare {
namespace {

using ::testing::HasSubstr;
using test::ExpectCeresFailsOnTheCliff;

// Restores the process's glog level after each test, whatever the test set it to.
class LimitCycleLoggingTest : public ::testing::Test {
 protected:
  void SetUp() override { saved_ = FLAGS_minloglevel; }
  void TearDown() override { FLAGS_minloglevel = saved_; }

 private:
  decltype(FLAGS_minloglevel) saved_ = 0;
};

TEST_F(LimitCycleLoggingTest, CeresFailureDoesNotReachStderr) {
  ASSERT_FALSE(google::IsGoogleLoggingInitialized());
  FLAGS_minloglevel = google::GLOG_INFO;
  ::testing::internal::CaptureStderr();
  ExpectCeresFailsOnTheCliff();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST_F(LimitCycleLoggingTest, TheApplicationsLogLevelIsAsItWasAfterwards) {
  FLAGS_minloglevel = google::GLOG_WARNING;
  ExpectCeresFailsOnTheCliff();
  EXPECT_EQ(FLAGS_minloglevel, google::GLOG_WARNING);
  test::VanDerPol vdp(1.0);
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = test::StateZeroSection("y=0", 1, CrossingDirection::kFalling, "x");
  EXPECT_TRUE(FindLimitCycle(vdp, *context, options).converged);
  EXPECT_EQ(FLAGS_minloglevel, google::GLOG_WARNING);
}

TEST_F(LimitCycleLoggingTest, ConcurrentSolvesLeaveTheLogLevelAsItWas) {
  FLAGS_minloglevel = google::GLOG_WARNING;
  ::testing::internal::CaptureStderr();
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([] {
      for (int k = 0; k < 3; ++k) ExpectCeresFailsOnTheCliff();
    });
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(FLAGS_minloglevel, google::GLOG_WARNING);
}

TEST_F(LimitCycleLoggingTest, PrintProgressPrintsCeresIterationsToStdout) {
  test::VanDerPol vdp(1.0, 2.4, 0.0);  // 20% off the cycle's amplitude (2.0086)
  auto context = vdp.CreateDefaultContext();
  LimitCycleFinderOptions options;
  options.section = test::StateZeroSection("y=0", 1, CrossingDirection::kFalling, "x");
  options.template_on_section = true;
  ::testing::internal::CaptureStdout();
  EXPECT_TRUE(FindLimitCycle(vdp, *context, options).converged);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  options.print_progress = true;
  ::testing::internal::CaptureStdout();
  EXPECT_TRUE(FindLimitCycle(vdp, *context, options).converged);
  const std::string progress = ::testing::internal::GetCapturedStdout();
  // Ceres' header line of the per-iteration table, then iteration 0.
  EXPECT_THAT(progress, HasSubstr("iter      cost      cost_change"));
  EXPECT_THAT(progress, HasSubstr("\n   0  "));
}

}  // namespace
}  // namespace poincare
