#include "poincare/testing/feedthrough_checks.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "poincare/framework/error.h"
#include "poincare/testing/internal/missing_inputs.h"
#include "poincare/testing/internal/random_sampler.h"
#include "poincare/testing/internal/report_format.h"

namespace poincare::testing {

using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;
using internal::FormatVector;
using internal::N;
using poincare::internal::StrCat;

namespace {

// True if the two values differ: by more than `tolerance`, or, for tolerance 0, in any
// bit (NaN equals NaN).
bool Differs(double a, double b, double tolerance) {
  if (std::isnan(a) && std::isnan(b)) return false;
  if (tolerance == 0.0) return std::bit_cast<std::uint64_t>(a) != std::bit_cast<std::uint64_t>(b);
  return !(std::abs(a - b) <= tolerance);
}

}  // namespace

AssertionResult CheckDirectFeedthrough(const System& system,
                                       const FeedthroughCheckOptions& options) {
  const std::unique_ptr<Context> context = system.CreateDefaultContext();
  return CheckDirectFeedthrough(system, *context, options);
}

AssertionResult CheckDirectFeedthrough(const System& system, const Context& context,
                                       const FeedthroughCheckOptions& options) {
  const char* function = "CheckDirectFeedthrough()";
  system.ValidateContext(context, function);
  POINCARE_THROW_UNLESS(options.num_samples >= 1 && options.input_scale > 0.0 &&
                            options.tolerance >= 0.0 && options.state_perturbation >= 0.0,
                        function, ": invalid options: need num_samples >= 1, input_scale > 0, "
                        "tolerance >= 0 and state_perturbation >= 0; they are ",
                        options.num_samples, ", ", options.input_scale, ", ", options.tolerance,
                        " and ", options.state_perturbation, ".");
  std::vector<int> inputs, outputs;
  for (int i = 0; i < system.num_input_ports(); ++i)
    if (system.get_input_port(i).get_data_type() == PortDataType::kVector) inputs.push_back(i);
  for (int j = 0; j < system.num_output_ports(); ++j)
    if (system.get_output_port(j).get_data_type() == PortDataType::kVector) outputs.push_back(j);
  const std::string where = StrCat("system '", system.GetPathName(), "'");
  if (inputs.empty() || outputs.empty())
    return AssertionSuccess() << function << ": " << where << " has no vector "
                              << (inputs.empty() ? "input" : "output")
                              << " ports; there is nothing to check.";

  std::unique_ptr<Context> base = context.Clone();
  internal::FixMissingInputsToZero(system, base.get());
  internal::Sampler sampler(options.seed);
  const int num_in = system.num_input_ports();
  const int num_out = system.num_output_ports();
  std::vector<std::vector<char>> changed(num_in, std::vector<char>(num_out, 0));
  std::vector<std::vector<char>> reported(num_in, std::vector<char>(num_out, 0));
  std::vector<std::string> violations;
  auto eval_fresh = [&](const Context& c, int j) -> Eigen::VectorXd {
    const std::unique_ptr<Context> fresh = c.Clone();
    return system.get_output_port(j).Eval(*fresh);
  };
  int sample = 0;
  try {
    for (sample = 0; sample < options.num_samples; ++sample) {
      std::unique_ptr<Context> point = base->Clone();
      if (sample > 0 && point->num_continuous_states() > 0)
        point->SetContinuousStateVector(
            point->CopyContinuousStateVector() +
            sampler.Vector(point->num_continuous_states(), options.state_perturbation));
      for (int i : inputs)
        point->FixInputPortValue(i, sampler.Vector(system.get_input_port(i).size(),
                                                   options.input_scale));
      std::vector<Eigen::VectorXd> y0(num_out);
      for (int j : outputs) y0[j] = eval_fresh(*point, j);
      for (int i : inputs) {
        const InputPort& in = system.get_input_port(i);
        std::unique_ptr<Context> moved = point->Clone();
        const Eigen::VectorXd u0 = in.Eval(*point);
        const Eigen::VectorXd u1 = sampler.Vector(in.size(), options.input_scale);
        moved->FixInputPortValue(i, u1);
        for (int j : outputs) {
          const Eigen::VectorXd y1 = eval_fresh(*moved, j);
          double largest = 0.0;
          int largest_k = -1;
          for (Eigen::Index k = 0; k < y1.size(); ++k)
            if (Differs(y0[j][k], y1[k], options.tolerance)) {
              const double d = std::abs(y1[k] - y0[j][k]);
              if (largest_k < 0 || !(d <= largest)) {
                largest = d;
                largest_k = static_cast<int>(k);
              }
            }
          if (largest_k < 0) continue;
          changed[i][j] = 1;
          if (system.HasDirectFeedthrough(i, j) || reported[i][j]) continue;
          reported[i][j] = 1;
          const OutputPort& out = system.get_output_port(j);
          violations.push_back(StrCat(
              where, " declares that output port '", out.get_name(),
              "' has no direct feedthrough from input port '", in.get_name(), "', but ",
              out.get_name(), " changed when only ", in.get_name(), " changed: at sample ",
              sample, " of ", options.num_samples, " (t = ", N(point->get_time()), " s), ",
              in.get_name(), " went from ", FormatVector(u0), " to ", FormatVector(u1),
              " and ", out.get_name(), " from ", FormatVector(y0[j]), " to ", FormatVector(y1),
              " (largest change ", N(largest), " in element ", largest_k, "; tolerance ",
              N(options.tolerance), ")."));
        }
      }
    }
  } catch (const std::exception& e) {
    return AssertionFailure() << function << ": evaluating the outputs of " << where
                              << " at sample " << sample << " threw: " << e.what();
  }
  std::vector<std::string> unused;
  int pairs = 0;
  for (int i : inputs)
    for (int j : outputs) {
      ++pairs;
      if (system.HasDirectFeedthrough(i, j) && !changed[i][j])
        unused.push_back(StrCat("output port '", system.get_output_port(j).get_name(),
                                "' declares direct feedthrough from input port '",
                                system.get_input_port(i).get_name(), "' but did not change in ",
                                options.num_samples, " samples"));
    }
  if (!violations.empty()) {
    AssertionResult failure = AssertionFailure();
    failure << function << ": " << violations[0];
    for (size_t k = 1; k < violations.size(); ++k) failure << "\nAlso: " << violations[k];
    failure << "\nA context caches such an output without watching the input, so it goes "
               "stale when the input changes, and DiagramBuilder::Build() cannot see an "
               "algebraic loop through it. Fix: add the input to the output's prerequisites "
               "(Prerequisites::Of({...}).AndInput(index)), or declare it with "
               "Prerequisites::All().";
    return failure;
  }
  AssertionResult success = AssertionSuccess();
  success << function << ": " << where << ": " << pairs
          << " input/output pairs behave as declared at " << options.num_samples
          << " samples.";
  for (const std::string& u : unused)
    success << "\nInformation: " << u
            << "; declaring it without feedthrough would break fewer algebraic loops, if it "
               "truly does not read the input.";
  return success;
}

}  // namespace poincare::testing
