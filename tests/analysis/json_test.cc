// The reports' JSON (analysis/json.h): DumpJson()'s text (numbers in shortest round-trip
// form, non-finite numbers as null, keys in insertion order) and the summary's fields.
#include "poincare/analysis/json.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace poincare {
namespace {

using Json = nlohmann::ordered_json;
using ::testing::HasSubstr;
using ::testing::StartsWith;

TEST(JsonTest, WritesNestedObjectsInInsertionOrder) {
  Json report = Json::object();
  report["converged"] = true;
  report["period"] = 0.5;
  report["name"] = "hop\"per";
  report["multipliers"] = Json::array({MultiplierToJson({1.0, -2.0})});
  EXPECT_EQ(DumpJson(report),
            R"({"converged":true,"period":0.5,"name":"hop\"per","multipliers":[{"re":1,"im":-2}]})");
  // Setting a key again keeps its place.
  report["period"] = 0.25;
  EXPECT_THAT(DumpJson(report), StartsWith(R"({"converged":true,"period":0.25,"name")"));
}

TEST(JsonTest, NumbersAreInShortestRoundTripForm) {
  // The form of FormatNumber() (std::to_chars), which the tools have always printed;
  // nlohmann's dump() writes 1.0, 0.0001, 123456.0 and -0.0 for the same doubles.
  const Json numbers = Json::array({1.0, 0.1, 1e-4, 1e-5, 1e20, 123456.0, -0.0,
                                    6.663286859323130189, 3, -7});
  EXPECT_EQ(DumpJson(numbers), "[1,0.1,1e-04,1e-05,1e+20,123456,-0,6.66328685932313,3,-7]");
  EXPECT_EQ(numbers[0].dump(), "1.0");  // why DumpJson() writes the numbers itself
  // Every double reads back as itself.
  for (const double x : {0.1, 1.0 / 3.0, 2.0 / 3.0 * 1e-300, 1.7976931348623157e308}) {
    const std::string text = DumpJson(Json(x));
    EXPECT_EQ(std::stod(text), x) << text;
  }
}

TEST(JsonTest, NonFiniteNumbersBecomeNull) {
  const Json values = Json::array({std::nan(""), INFINITY, -INFINITY, 0.1});
  EXPECT_EQ(DumpJson(values), "[null,null,null,0.1]");
}

TEST(JsonTest, VectorsBecomeArrays) {
  EXPECT_EQ(DumpJson(VectorToJson(Eigen::Vector3d(1.0, 2.5, -3.0))), "[1,2.5,-3]");
  EXPECT_EQ(DumpJson(VectorToJson(Eigen::VectorXd())), "[]");
}

TEST(JsonTest, StringsAreEscapedAndBytesThatAreNotUtf8DoNotThrow) {
  EXPECT_EQ(DumpJson(Json("a\nb\t\"c\"\\")), R"("a\nb\t\"c\"\\")");
  // A byte that is not UTF-8 (from a user's file name, say) becomes U+FFFD.
  EXPECT_EQ(DumpJson(Json(std::string("x\xff"))), "\"x\xef\xbf\xbd\"");
}

TEST(JsonTest, ASummaryHasItsFieldsInTheirOrderWithUnknownValuesNull) {
  LimitCycleSummary summary;  // not run: period, spectral radius and residual unknown (-1)
  summary.coordinate_names = {"x"};
  summary.fixed_point = Eigen::VectorXd::Constant(1, 2.5);
  summary.multipliers = Eigen::VectorXcd::Constant(1, std::complex<double>(0.5, 0.0));
  summary.num_iterations = 3;
  const std::string termination = to_string(summary.termination_type);
  EXPECT_EQ(DumpJson(Json(summary)),
            R"({"converged":false,"termination":")" + termination +
                R"(","message":")" + summary.message +
                R"(","period":null,"coordinate_names":["x"],"fixed_point":[2.5],)"
                R"("multipliers":[{"re":0.5,"im":0}],"spectral_radius":null,"stable":false,)"
                R"("iterations":3,"simulations":-1,"residual_norm":null,"jacobian":")" +
                to_string(summary.jacobian_method) +
                R"(","smooth":false,"return_map_jacobian":[]})");
}

TEST(JsonTest, ASweepListsItsComputedPointsOnly) {
  ParameterSweepResult result;
  result.mode = SweepMode::kSimulation;
  result.axis_names = {"mu"};
  result.num_threads = 2;
  result.wall_time_sec = 0.5;
  result.points.resize(2);
  result.points[0].computed = true;
  result.points[0].values = {1.5};
  result.points[0].succeeded = true;
  result.points[0].end_time_sec = 10.0;
  result.points[0].final_state = Eigen::Vector2d(1.0, -1.0);
  const std::string json = DumpJson(Json(result));
  EXPECT_EQ(json, R"({"mode":"simulation","axes":["mu"],"threads":2,"wall_time_sec":0.5,)"
                  R"("stopped":false,"points":[{"values":[1.5],"succeeded":true,"end_time":10,)"
                  R"("final_state":[1,-1],"message":""}]})");
}

TEST(JsonTest, ABasinSamplingListsItsSamples) {
  BasinResult result;
  result.coordinate_names = {"x"};
  result.counts = {1};
  result.samples.resize(1);
  result.samples[0].computed = true;
  result.samples[0].start = Eigen::VectorXd::Constant(1, 0.25);
  result.samples[0].end = Eigen::VectorXd::Constant(1, 1.0);
  result.samples[0].cycle = 0;
  result.samples[0].crossings = 4;
  result.samples[0].time_sec = 2.0;
  EXPECT_THAT(DumpJson(Json(result)),
              HasSubstr(R"("samples":[{"start":[0.25],"end":[1],"cycle":0,"crossings":4,)"
                        R"("time":2,"message":""}])"));
}

}  // namespace
}  // namespace poincare
