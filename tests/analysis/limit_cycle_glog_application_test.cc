// FindLimitCycle in an application that initialized glog itself: the finder leaves glog's
// settings alone, and the application's log gets Ceres' messages. (Its own executable, since
// glog cannot be uninitialized for the other tests.)
#include <glog/logging.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "ceres_failure.h"

namespace poincare {
namespace {

TEST(LimitCycleGlogApplicationTest, AnInitializedGlogKeepsItsSettingsAndGetsCeresMessages) {
  google::InitGoogleLogging("limit_cycle_glog_application_test");
  FLAGS_logtostderr = true;  // no log files
  FLAGS_minloglevel = google::GLOG_INFO;
  ::testing::internal::CaptureStderr();
  test::ExpectCeresFailsOnTheCliff();
  const std::string logged = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(FLAGS_minloglevel, google::GLOG_INFO);
  EXPECT_THAT(logged, ::testing::HasSubstr("Terminating: Residual and Jacobian evaluation failed."));
  google::ShutdownGoogleLogging();
}

}  // namespace
}  // namespace poincare
