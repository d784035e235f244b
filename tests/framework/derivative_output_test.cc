// DerivativeOutput: a leaf's fixed-size view of its segment of the root derivative.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poincare/framework/derivative_output.h"
#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/testing/matchers.h"

namespace poincare {
namespace {

using poincare::testing::ThrowsWithMessage;

// Three states; writes its derivatives in one of several ways.
class Writer final : public LeafSystem {
 public:
  enum class How { kComma, kSegments, kNoAlias, kOutOfRange, kNoAliasWrongSize };
  explicit Writer(How how) : how_(how) { DeclareContinuousState(Eigen::Vector3d(1.0, 2.0, 3.0)); }

 private:
  void DoCalcTimeDerivatives(const LeafContext& c, DerivativeOutput* xdot) const final {
    const auto& x = c.get_continuous_state();
    switch (how_) {
      case How::kComma:
        *xdot << x[2], x[1], x[0];
        break;
      case How::kSegments:
        xdot->head(1) = x.tail(1);
        xdot->segment<1>(1) = x.segment<1>(1);
        (*xdot)(2) = x[0];
        break;
      case How::kNoAlias: {
        Eigen::Matrix3d P;
        P << 0, 0, 1, 0, 1, 0, 1, 0, 0;
        xdot->noalias() = P * x;
        break;
      }
      case How::kOutOfRange:
        xdot->segment(2, 2).setZero();
        break;
      case How::kNoAliasWrongSize:
        xdot->noalias() = Eigen::Matrix2d::Identity() * x.head(2);
        break;
    }
  }
  How how_;
};

Eigen::VectorXd Derivatives(const System& system) {
  const auto context = system.CreateDefaultContext();
  Eigen::VectorXd xdot;
  system.CalcTimeDerivatives(*context, &xdot);
  return xdot;
}

TEST(DerivativeOutputTest, WritesTheRootDerivativeInPlaceEveryWay) {
  // Each way writes (x2, x1, x0) = (3, 2, 1) exactly, alone and inside a diagram whose
  // first leaf puts this one's segment at offset 3.
  for (Writer::How how : {Writer::How::kComma, Writer::How::kSegments, Writer::How::kNoAlias}) {
    Writer alone(how);
    EXPECT_EQ(Derivatives(alone), Eigen::Vector3d(3.0, 2.0, 1.0));
    DiagramBuilder builder;
    builder.AddNamedSystem("first", std::make_unique<Writer>(Writer::How::kComma));
    builder.AddNamedSystem("second", std::make_unique<Writer>(how));
    const auto diagram = builder.Build();
    Eigen::VectorXd expected(6);
    expected << 3.0, 2.0, 1.0, 3.0, 2.0, 1.0;
    EXPECT_EQ(Derivatives(*diagram), expected);
  }
}

TEST(DerivativeOutputTest, ASegmentOutsideTheDerivativesIsAnErrorNamingTheSystem) {
  DiagramBuilder builder;
  builder.AddNamedSystem("writer", std::make_unique<Writer>(Writer::How::kOutOfRange));
  const auto diagram = builder.Build("d");
  EXPECT_THAT([&] { Derivatives(*diagram); },
              ThrowsWithMessage("system 'd/writer' wrote elements \\[2, 4\\) of its time "
                                "derivatives; it has 3 continuous states"));
}

TEST(DerivativeOutputTest, ANoAliasProductOfTheWrongSizeIsAnErrorNamingTheSystem) {
  Writer writer(Writer::How::kNoAliasWrongSize);
  writer.set_name("writer");
  EXPECT_THAT([&] { Derivatives(writer); },
              ThrowsWithMessage("system 'writer' assigned a vector of size 2 to its time "
                                "derivatives; it has 3 continuous states"));
}

TEST(DerivativeOutputTest, CalcTimeDerivativesIntoAnOutputChecksItsSize) {
  Writer writer(Writer::How::kComma);
  writer.set_name("writer");
  const auto context = writer.CreateDefaultContext();
  Eigen::VectorXd storage = Eigen::VectorXd::Zero(2);
  DerivativeOutput output(&storage, writer);
  EXPECT_THAT([&] { writer.CalcTimeDerivatives(*context, &output); },
              ThrowsWithMessage("system 'writer' has 3 continuous states but the output has 2 "
                                "elements"));
}

}  // namespace
}  // namespace poincare
