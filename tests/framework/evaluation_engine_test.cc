// The evaluation engine: one contiguous continuous state viewed by the leaves, validity by
// epochs (with the precision of the declared prerequisites, through connections), typed
// cache entries, scratch entries, and the switch that disables caching.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/diagram_context.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/simulator.h"
#include "poincare/testing/consistency_checks.h"
#include "poincare/testing/matchers.h"
#include "test_systems.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;

// x' = -x (2 states), with outputs that read only the time, only the state, and the
// input (which comes from elsewhere); a typed cache entry (the state as a std::vector,
// prerequisite: the state) and a scratch entry (a counter).
class Tracer final : public LeafSystem {
 public:
  Tracer() {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(Eigen::Vector2d(1.0, 2.0));
    of_time_ = DeclareVectorOutputPort(
                   "of_time", 1,
                   [](const LeafContext& c, Eigen::VectorXd* y) { (*y)[0] = 2.0 * c.get_time(); },
                   Prerequisites::Of({Source::kTime}))
                   .get_index();
    of_state_ = DeclareVectorOutputPort(
                    "of_state", 2,
                    [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
                    Prerequisites::Of({Source::kContinuousState}))
                    .get_index();
    of_input_ = DeclareVectorOutputPort(
                    "of_input", 1,
                    [this](const LeafContext& c, Eigen::VectorXd* y) {
                      *y = 3.0 * get_input_port(0).Eval(c);
                    },
                    Prerequisites::None().AndInput(0))
                    .get_index();
    as_list_ = DeclareCacheEntry<std::vector<double>>(
        "state as a list", {}, [](const LeafContext& c, std::vector<double>* list) {
          list->assign(c.get_continuous_state().begin(), c.get_continuous_state().end());
        },
        Prerequisites::Of({Source::kContinuousState}));
    counter_ = DeclareScratchEntry<int>("counter", 7);
  }
  long long count(const LeafContext& c, int output) const {
    return c.cache_entry_computation_count(output_cache_index(output));
  }
  long long list_count(const LeafContext& c) const {
    return c.cache_entry_computation_count(as_list_.get());
  }
  const std::vector<double>& EvalList(const LeafContext& c) const {
    return EvalCacheEntry(c, as_list_);
  }
  int& Counter(const LeafContext& c) const { return GetMutableScratch(c, counter_); }
  int of_time_ = -1, of_state_ = -1, of_input_ = -1;

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    *xdot = -c.get_continuous_state();
  }
  CacheIndex<std::vector<double>> as_list_;
  ScratchIndex<int> counter_;
};

// y = t (time only), for feeding a Tracer's input.
class Clock final : public LeafSystem {
 public:
  Clock() {
    DeclareVectorOutputPort(
        "t", 1, [](const LeafContext& c, Eigen::VectorXd* y) { (*y)[0] = c.get_time(); },
        Prerequisites::Of({Source::kTime}));
  }
};

// A lag x' = u - x fed by a clock, and a tracer fed by the clock: states (lag x; tracer
// x1, x2) in that order.
class EngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    DiagramBuilder builder;
    auto* clock = builder.AddNamedSystem("clock", std::make_unique<Clock>());
    lag_ = builder.AddNamedSystem("lag", std::make_unique<test::TestIntegrator>(1));
    tracer_ = builder.AddNamedSystem("tracer", std::make_unique<Tracer>());
    builder.Connect(clock->get_output_port(0), lag_->get_input_port(0));
    builder.Connect(clock->get_output_port(0), tracer_->get_input_port(0));
    diagram_ = builder.Build();
    context_ = diagram_->CreateDefaultContext();
    tracer_context_ =
        &static_cast<const LeafContext&>(diagram_->GetSubsystemContext(*tracer_, *context_));
  }
  void EvalTracerOutputs() const {
    for (int j = 0; j < tracer_->num_output_ports(); ++j)
      tracer_->get_output_port(j).Eval(*tracer_context_);
  }

  test::TestIntegrator* lag_{};
  Tracer* tracer_{};
  std::unique_ptr<Diagram> diagram_;
  std::unique_ptr<Context> context_;
  const LeafContext* tracer_context_{};
};

TEST_F(EngineTest, LeafStateViewsAliasTheRootVector) {
  // The tracer is the third leaf (after the clock and the lag): its segment starts at 1.
  const double* root = context_->get_continuous_state_vector().data();
  EXPECT_EQ(tracer_context_->get_continuous_state().data(), root + 1);
  EXPECT_EQ(context_->get_leaf_context(1).get_continuous_state().data(), root);
  context_->SetContinuousStateVector(Eigen::Vector3d(4.0, 5.0, 6.0));
  EXPECT_EQ(tracer_context_->get_continuous_state()[1], 6.0);  // the value just set, exactly
}

TEST_F(EngineTest, ALeafWriteIsSeenInTheRootVector) {
  auto& tracer = static_cast<LeafContext&>(
      diagram_->GetMutableSubsystemContext(*tracer_, context_.get()));
  tracer.GetMutableContinuousState()[0] = -8.0;
  EXPECT_EQ(context_->CopyContinuousStateVector()[1], -8.0);
}

TEST_F(EngineTest, SettingTheStateDoesNotRecomputeTimeOnlyEntries) {
  EvalTracerOutputs();
  const long long time_before = tracer_->count(*tracer_context_, tracer_->of_time_);
  const long long state_before = tracer_->count(*tracer_context_, tracer_->of_state_);
  const long long input_before = tracer_->count(*tracer_context_, tracer_->of_input_);
  context_->SetContinuousStateVector(Eigen::Vector3d(0.5, 0.25, 0.125));
  EvalTracerOutputs();
  EXPECT_EQ(tracer_->count(*tracer_context_, tracer_->of_time_), time_before);
  // The input comes from the clock (time only): not recomputed either.
  EXPECT_EQ(tracer_->count(*tracer_context_, tracer_->of_input_), input_before);
  EXPECT_EQ(tracer_->count(*tracer_context_, tracer_->of_state_), state_before + 1);
  EXPECT_THAT(tracer_->get_output_port(tracer_->of_state_).Eval(*tracer_context_),
              IsNear(Eigen::Vector2d(0.25, 0.125), 0.0));
}

TEST_F(EngineTest, SettingTheTimeRecomputesEntriesFedByATimeSourceOnly) {
  EvalTracerOutputs();
  const long long state_before = tracer_->count(*tracer_context_, tracer_->of_state_);
  const long long input_before = tracer_->count(*tracer_context_, tracer_->of_input_);
  context_->SetTime(2.5);
  EvalTracerOutputs();
  EXPECT_EQ(tracer_->count(*tracer_context_, tracer_->of_state_), state_before);
  EXPECT_EQ(tracer_->count(*tracer_context_, tracer_->of_input_), input_before + 1);
  // 3 u with u = t = 2.5 s, exactly representable.
  EXPECT_EQ(tracer_->get_output_port(tracer_->of_input_).Eval(*tracer_context_)[0], 7.5);
}

TEST_F(EngineTest, ASubcontextTimeIsTheRootTime) {
  context_->SetTime(1.25);
  EXPECT_EQ(tracer_context_->get_time(), 1.25);
}

TEST_F(EngineTest, TypedCacheEntryIsComputedOnceUntilItsStateChanges) {
  EXPECT_EQ(tracer_->EvalList(*tracer_context_), (std::vector<double>{1.0, 2.0}));
  tracer_->EvalList(*tracer_context_);
  EXPECT_EQ(tracer_->list_count(*tracer_context_), 1);
  context_->SetTime(3.0);  // not a prerequisite
  tracer_->EvalList(*tracer_context_);
  EXPECT_EQ(tracer_->list_count(*tracer_context_), 1);
  context_->SetContinuousStateVector(Eigen::Vector3d(0.0, -1.0, -2.0));
  EXPECT_EQ(tracer_->EvalList(*tracer_context_), (std::vector<double>{-1.0, -2.0}));
  EXPECT_EQ(tracer_->list_count(*tracer_context_), 2);
}

TEST_F(EngineTest, ScratchEntryIsWritableFromAConstContextAndNotCopied) {
  EXPECT_EQ(tracer_->Counter(*tracer_context_), 7);  // the model value
  tracer_->Counter(*tracer_context_) = 42;
  EXPECT_EQ(tracer_->Counter(*tracer_context_), 42);
  const auto copy = context_->Clone();
  const auto& tracer_copy =
      static_cast<const LeafContext&>(diagram_->GetSubsystemContext(*tracer_, *copy));
  EXPECT_EQ(tracer_->Counter(tracer_copy), 7);
  auto other = diagram_->CreateDefaultContext();
  other->SetFrom(*context_);
  EXPECT_EQ(tracer_->Counter(static_cast<const LeafContext&>(
                diagram_->GetSubsystemContext(*tracer_, *other))),
            7);
}

TEST_F(EngineTest, WithCachingOffEveryEvaluationRecomputes) {
  context_->set_caching_enabled(false);
  for (int i = 0; i < 3; ++i) tracer_->get_output_port(tracer_->of_time_).Eval(*tracer_context_);
  EXPECT_EQ(tracer_->count(*tracer_context_, tracer_->of_time_), 3);
  EXPECT_FALSE(tracer_context_->is_caching_enabled());  // one setting for the tree
}

TEST_F(EngineTest, CloneHasItsOwnStorage) {
  const auto copy = context_->Clone();
  EXPECT_NE(copy->get_continuous_state_vector().data(),
            context_->get_continuous_state_vector().data());
  context_->SetContinuousStateVector(Eigen::Vector3d::Zero());
  EXPECT_THAT(copy->CopyContinuousStateVector(), IsNear(Eigen::Vector3d(0.0, 1.0, 2.0), 0.0));
}

TEST_F(EngineTest, ASubdiagramStateIsSetInItsSegmentOfTheRoot) {
  DiagramBuilder outer;
  auto* inner = outer.AddNamedSystem("inner", [] {
    DiagramBuilder b;
    auto* lag = b.AddNamedSystem("lag", std::make_unique<test::TestIntegrator>(2));
    b.ExportInput(lag->get_input_port(0), "u");
    return b.Build("inner");
  }());
  auto* first = outer.AddNamedSystem("first", std::make_unique<test::TestIntegrator>(1));
  auto* zero = outer.AddNamedSystem(
      "zero", std::make_unique<test::TestConstant>(Eigen::VectorXd::Zero(2)));
  auto* zero1 = outer.AddNamedSystem(
      "zero1", std::make_unique<test::TestConstant>(Eigen::VectorXd::Zero(1)));
  outer.Connect(zero->get_output_port(0), inner->get_input_port(0));
  outer.Connect(zero1->get_output_port(0), first->get_input_port(0));
  const auto diagram = outer.Build();
  auto root = diagram->CreateDefaultContext();
  diagram->GetMutableSubsystemContext(*inner, root.get())
      .SetContinuousStateVector(Eigen::Vector2d(3.0, 4.0));
  // Leaves: inner/lag (2 states), first (1).
  EXPECT_THAT(root->CopyContinuousStateVector(), IsNear(Eigen::Vector3d(3.0, 4.0, 0.0), 0.0));
}

TEST(EngineStandaloneTest, AStandaloneLeafOwnsItsStateAndFixedInputsFeedIt) {
  Tracer tracer;
  auto context = tracer.CreateDefaultContext();
  auto& leaf = static_cast<LeafContext&>(*context);
  EXPECT_EQ(leaf.get_continuous_state().data(), context->get_continuous_state_vector().data());
  leaf.FixInputPortValue(0, Eigen::VectorXd::Constant(1, 2.0));
  EXPECT_EQ(tracer.get_output_port(tracer.of_input_).Eval(leaf)[0], 6.0);  // 3 u
  leaf.FixInputPortValue(0, Eigen::VectorXd::Constant(1, -1.0));
  EXPECT_EQ(tracer.get_output_port(tracer.of_input_).Eval(leaf)[0], -3.0);
  EXPECT_EQ(tracer.count(leaf, tracer.of_input_), 2);
}

// y = x, but declared as reading only the time: a missing prerequisite.
class Forgetful final : public LeafSystem {
 public:
  Forgetful() {
    DeclareContinuousState(Eigen::VectorXd::Ones(1), {"x"});
    DeclareVectorOutputPort(
        "y", 1, [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        Prerequisites::Of({Source::kTime}));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    (*xdot)[0] = -get_output_port(0).Eval(c)[0];
  }
};

// Dormand-Prince evaluates its last two stages at the same time t + h with different
// states, so a cached y read there is stale.
TEST(EngineStandaloneTest, TheCachingCheckFindsAMissingPrerequisite) {
  Forgetful system;
  const auto context = system.CreateDefaultContext();
  const ::testing::AssertionResult result =
      testing::CheckSameResultsWithoutCaching(system, *context);
  EXPECT_FALSE(result);
  EXPECT_THAT(result.message(), ::testing::HasSubstr("with caching (A) and without (B) differs"));
  EXPECT_THAT(result.message(), ::testing::HasSubstr("prerequisites"));
}

TEST(EngineStandaloneTest, TheCachingCheckPassesWithCompletePrerequisites) {
  Tracer tracer;
  auto context = tracer.CreateDefaultContext();
  context->FixInputPortValue(0, Eigen::VectorXd::Ones(1));
  EXPECT_TRUE(testing::CheckSameResultsWithoutCaching(tracer, *context));
}

}  // namespace
}  // namespace poincare
