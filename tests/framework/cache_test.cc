// The cache: outputs are computed on demand, once, and recomputed exactly when something
// they depend on changes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/diagram_context.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/matchers.h"
#include "test_systems.h"

namespace poincare {
namespace {

using poincare::testing::IsNear;

// One output per source kind, plus one that reads its own "x" output twice per
// derivative evaluation.
class Probe final : public LeafSystem {
 public:
  enum Output { kOfTime, kOfState, kOfDiscrete, kOfAbstract, kOfParameter, kOfInput, kOfAll };
  Probe() {
    DeclareVectorInputPort("u", 1);
    DeclareContinuousState(1);
    DeclareDiscreteState(Eigen::VectorXd::Zero(1));
    DeclareAbstractState<int>(0);
    DeclareNumericParameter("p", Eigen::VectorXd::Ones(1));
    auto one = [](double v) { return Eigen::VectorXd::Constant(1, v); };
    DeclareVectorOutputPort(
        "of_time", 1, [one](const LeafContext& c, Eigen::VectorXd* y) { *y = one(c.get_time()); },
        Prerequisites::Of({Source::kTime}));
    DeclareVectorOutputPort(
        "of_state", 1,
        [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
    DeclareVectorOutputPort(
        "of_discrete", 1,
        [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_discrete_state(0); },
        Prerequisites::Of({Source::kDiscreteState}));
    DeclareVectorOutputPort(
        "of_abstract", 1,
        [one](const LeafContext& c, Eigen::VectorXd* y) { *y = one(c.get_abstract_state<int>(0)); },
        Prerequisites::Of({Source::kAbstractState}));
    DeclareVectorOutputPort(
        "of_parameter", 1,
        [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_numeric_parameter(0); },
        Prerequisites::Of({Source::kParameters}));
    DeclareVectorOutputPort(
        "of_input", 1,
        [this](const LeafContext& c, Eigen::VectorXd* y) { *y = get_input_port(0).Eval(c); },
        Prerequisites::None().AndInput(0));
    DeclareVectorOutputPort(
        "of_all", 1,
        [this](const LeafContext& c, Eigen::VectorXd* y) {
          *y = c.get_continuous_state() + get_input_port(0).Eval(c);
        });
  }
  long long count(const LeafContext& context, Output output) const {
    return context.cache_entry_computation_count(output_cache_index(output));
  }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    // Reads the same output twice: the second read must come from the cache.
    *xdot = -get_output_port(kOfAll).Eval(c) - 0.0 * get_output_port(kOfAll).Eval(c);
  }
};

class CacheTest : public ::testing::Test {
 protected:
  void SetUp() override {
    DiagramBuilder builder;
    source_ = builder.AddNamedSystem("source", std::make_unique<test::TestIntegrator>(1));
    auto* drive = builder.AddNamedSystem("drive", std::make_unique<test::TestConstant>(Eigen::VectorXd::Ones(1)));
    probe_ = builder.AddNamedSystem("probe", std::make_unique<Probe>());
    builder.Connect(drive->get_output_port(0), source_->get_input_port(0));
    builder.Connect(source_->get_output_port(0), probe_->get_input_port(0));
    diagram_ = builder.Build();
    context_ = diagram_->CreateDefaultContext();
    probe_context_ = static_cast<LeafContext*>(&diagram_->GetMutableSubsystemContext(*probe_, context_.get()));
    for (int j = 0; j < probe_->num_output_ports(); ++j) probe_->get_output_port(j).Eval(*probe_context_);
  }
  long long Count(Probe::Output output) const { return probe_->count(*probe_context_, output); }
  void EvalAll() {
    for (int j = 0; j < probe_->num_output_ports(); ++j) probe_->get_output_port(j).Eval(*probe_context_);
  }
  // Counts how many times each output was recomputed by `change` followed by EvalAll().
  std::vector<long long> RecomputedBy(const std::function<void()>& change) {
    std::vector<long long> before;
    for (int j = 0; j < probe_->num_output_ports(); ++j) before.push_back(Count(Probe::Output(j)));
    change();
    EvalAll();
    std::vector<long long> delta;
    for (int j = 0; j < probe_->num_output_ports(); ++j)
      delta.push_back(Count(Probe::Output(j)) - before[j]);
    return delta;
  }

  test::TestIntegrator* source_{};
  Probe* probe_{};
  std::unique_ptr<Diagram> diagram_;
  std::unique_ptr<Context> context_;
  LeafContext* probe_context_{};
};

//                         time state disc abst param input all
using Counts = std::vector<long long>;

TEST_F(CacheTest, OutputComputedOncePerDerivativeEvaluation) {
  Eigen::VectorXd xdot;
  for (int i = 0; i < 3; ++i) {
    context_->SetContinuousStateVector(Eigen::Vector2d(0.1 * i, 0.2 * i));
    const long long before = Count(Probe::kOfAll);
    diagram_->CalcTimeDerivatives(*context_, &xdot);
    EXPECT_EQ(Count(Probe::kOfAll) - before, 1);
  }
}

TEST_F(CacheTest, NothingRecomputedWithoutChange) {
  EXPECT_EQ(RecomputedBy([] {}), (Counts{0, 0, 0, 0, 0, 0, 0}));
}

TEST_F(CacheTest, TimeChangeRecomputesOnlyTimeDependents) {
  EXPECT_EQ(RecomputedBy([&] { context_->SetTime(1.5); }), (Counts{1, 0, 0, 0, 0, 0, 1}));
}

TEST_F(CacheTest, OwnStateChangeRecomputesStateDependents) {
  EXPECT_EQ(RecomputedBy([&] { probe_context_->SetContinuousState(Eigen::VectorXd::Constant(1, 2.0)); }),
            (Counts{0, 1, 0, 0, 0, 0, 1}));
}

TEST_F(CacheTest, DiscreteStateChangeRecomputesDiscreteDependents) {
  EXPECT_EQ(RecomputedBy([&] { probe_context_->SetDiscreteState(0, Eigen::VectorXd::Ones(1)); }),
            (Counts{0, 0, 1, 0, 0, 0, 1}));
}

TEST_F(CacheTest, AbstractStateChangeRecomputesAbstractDependents) {
  EXPECT_EQ(RecomputedBy([&] { probe_context_->GetMutableAbstractState<int>(0) = 7; }),
            (Counts{0, 0, 0, 1, 0, 0, 1}));
}

TEST_F(CacheTest, ParameterChangeRecomputesParameterDependents) {
  EXPECT_EQ(RecomputedBy([&] { probe_context_->SetNumericParameter(0, Eigen::VectorXd::Zero(1)); }),
            (Counts{0, 0, 0, 0, 1, 0, 1}));
}

TEST_F(CacheTest, UpstreamStateChangeRecomputesInputDependents) {
  // The probe's input comes from the source integrator's state.
  auto& source_context = static_cast<LeafContext&>(diagram_->GetMutableSubsystemContext(*source_, context_.get()));
  EXPECT_EQ(RecomputedBy([&] { source_context.SetContinuousState(Eigen::VectorXd::Constant(1, 3.0)); }),
            (Counts{0, 0, 0, 0, 0, 1, 1}));
  EXPECT_EQ(probe_->get_output_port(Probe::kOfInput).Eval(*probe_context_)[0], 3.0);
}

TEST_F(CacheTest, FixedInputChangeRecomputesInputDependents) {
  EXPECT_EQ(RecomputedBy([&] { probe_context_->FixInputPortValue(0, Eigen::VectorXd::Constant(1, 5.0)); }),
            (Counts{0, 0, 0, 0, 0, 1, 1}));
}

TEST_F(CacheTest, CloneStartsWithSameValuesAndEmptyCache) {
  probe_context_->SetContinuousState(Eigen::VectorXd::Constant(1, 4.0));
  auto copy = context_->Clone();
  EXPECT_THAT(copy->CopyContinuousStateVector(),
              IsNear(context_->CopyContinuousStateVector(), 0.0));
  const auto& probe_copy = static_cast<const LeafContext&>(diagram_->GetSubsystemContext(*probe_, *copy));
  EXPECT_EQ(probe_->count(probe_copy, Probe::kOfState), 0);
  EXPECT_EQ(probe_->get_output_port(Probe::kOfState).Eval(probe_copy)[0], 4.0);
}

// y = 4 of size 1, from a calc function that resizes its value to 3 on its first call only.
class ResizesOnce final : public LeafSystem {
 public:
  ResizesOnce() {
    DeclareVectorOutputPort(
        "y", 1,
        [this](const LeafContext&, Eigen::VectorXd* y) {
          if (calls_++ == 0) y->resize(3);
          (*y)[0] = 4.0;
        },
        Prerequisites::None());
  }

 private:
  mutable int calls_ = 0;
};

TEST(CacheErrorTest, ACalcFunctionThatResizedItsValueOnceFailsOnlyThatEvaluation) {
  const ResizesOnce system;
  const auto context = system.CreateDefaultContext();
  EXPECT_THAT([&] { system.get_output_port(0).Eval(*context); },
              testing::ThrowsWithMessage("resized its value to 3; expected 1"));
  EXPECT_THAT(system.get_output_port(0).Eval(*context),
              IsNear(Eigen::VectorXd::Constant(1, 4.0), 0.0));
}

// y = elements [1, 3) of a state of 3, as a state output.
class StateSegment final : public LeafSystem {
 public:
  StateSegment() {
    DeclareContinuousState(Eigen::Vector3d(1.0, 2.0, 3.0));
    DeclareStateOutputPort("y", 1, 2);
  }
};

TEST(StateOutputTest, IsTheStateSegmentAndFollowsTheState) {
  const StateSegment system;
  const auto context = system.CreateDefaultContext();
  EXPECT_EQ(system.get_output_port(0).size(), 2);
  EXPECT_THAT(system.get_output_port(0).Eval(*context), IsNear(Eigen::Vector2d(2.0, 3.0), 0.0));
  context->SetContinuousStateVector(Eigen::Vector3d(-1.0, -2.0, -3.0));
  EXPECT_THAT(system.get_output_port(0).Eval(*context),
              IsNear(Eigen::Vector2d(-2.0, -3.0), 0.0));
}

TEST(StateOutputTest, AStateOutputBeforeTheStateIsRefused) {
  class Early final : public LeafSystem {
   public:
    Early() {
      set_name("early");
      DeclareStateOutputPort("x");
      DeclareContinuousState(2);
    }
  };
  EXPECT_THAT([] { Early(); },
              testing::ThrowsWithMessage("output port 'x' of system 'early': the system has no "
                                         "continuous state yet; declare the continuous state "
                                         "first"));
}

TEST(StateOutputTest, ARangeOutsideTheStateIsRefusedWithTheRange) {
  class TooLong final : public LeafSystem {
   public:
    TooLong() {
      set_name("too_long");
      DeclareContinuousState(2);
      DeclareStateOutputPort("y", 1, 2);
    }
  };
  EXPECT_THAT([] { TooLong(); },
              testing::ThrowsWithMessage("output port 'y' of system 'too_long' is elements "
                                         "\\[1, 3\\) of a continuous state of 2 elements"));
  class Shrinks final : public LeafSystem {
   public:
    Shrinks() {
      set_name("shrinks");
      DeclareContinuousState(3);
      DeclareStateOutputPort("q", 0, 3);
      DeclareContinuousState(2);
    }
  };
  EXPECT_THAT([] { Shrinks(); },
              testing::ThrowsWithMessage("system 'shrinks': the state output 'q' \\(elements "
                                         "\\[0, 3\\)\\) was declared on a continuous state of 3 "
                                         "elements, and this one has 2"));
}

// A system that declares after it made a context: every Declare*() refuses, naming the
// function, and leaves the system as it was (no port without its cache entry).
class DeclaresLate final : public LeafSystem {
 public:
  DeclaresLate() {
    set_name("late");
    DeclareContinuousState(1);
    DeclareVectorOutputPort(
        "y", 1, [](const LeafContext& c, Eigen::VectorXd* y) { *y = c.get_continuous_state(); },
        Prerequisites::Of({Source::kContinuousState}));
  }
  void DeclareMore(int which) {
    auto calc = [](const LeafContext&, Eigen::VectorXd* y) { y->setZero(); };
    switch (which) {
      case 0: DeclareVectorOutputPort("z", 1, calc); break;
      case 1: DeclareStateOutputPort("x"); break;
      case 2: DeclareAbstractOutputPort<int>("n", 0, [](const LeafContext&, int*) {}); break;
      case 3: DeclareVectorCacheEntry("c", 1, calc); break;
      case 4: DeclareAbstractInputPort<int>("a", 0); break;
      case 5: DeclareAbstractState<int>(0); break;
    }
  }
};

TEST(DeclarationTest, ADeclarationAfterAContextWasMadeIsRefusedAndLeavesNothing) {
  const char* functions[] = {"DeclareVectorOutputPort\\(\\)", "DeclareStateOutputPort\\(\\)",
                             "DeclareAbstractOutputPort\\(\\)", "DeclareVectorCacheEntry\\(\\)",
                             "DeclareAbstractInputPort\\(\\)", "DeclareAbstractState\\(\\)"};
  for (int which = 0; which < 6; ++which) {
    DeclaresLate system;
    system.CreateDefaultContext();
    EXPECT_THAT([&] { system.DeclareMore(which); },
                testing::ThrowsWithMessage(std::string("LeafSystem::") + functions[which] +
                                           ": system 'late' already made a context"));
    EXPECT_EQ(system.num_output_ports(), 1) << which;
    EXPECT_EQ(system.num_input_ports(), 0) << which;
    EXPECT_EQ(system.num_abstract_states(), 0) << which;
    // The context it makes still has every declared entry, and evaluates.
    const auto context = system.CreateDefaultContext();
    EXPECT_EQ(system.get_output_port(0).Eval(*context).size(), 1) << which;
  }
}

TEST(DeclarationTest, ACacheEntryIsFoundByNameOrTheEntriesAreListed) {
  const DeclaresLate system;
  EXPECT_EQ(system.GetCacheEntryIndex("output y"), 0);
  EXPECT_THAT([&] { system.GetCacheEntryIndex("y"); },
              testing::ThrowsWithMessage("system 'late' has no cache entry named 'y'; its "
                                         "entries are 'output y'"));
}

TEST(DeclarationTest, AnEmptyPerStepUpdateIsRefused) {
  class EmptyUpdate final : public LeafSystem {
   public:
    EmptyUpdate() {
      set_name("empty");
      DeclarePerStepUpdate({});
    }
  };
  EXPECT_THAT([] { EmptyUpdate(); },
              testing::ThrowsWithMessage("DeclarePerStepUpdate\\(\\): system 'empty': the update "
                                         "function is empty"));
}

}  // namespace
}  // namespace poincare
