#include "poincare/testing/guard_reset_checks.h"

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"
#include "poincare/framework/system_names.h"
#include "poincare/testing/internal/named_items.h"
#include "poincare/testing/internal/report_format.h"

namespace poincare::testing {

using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;
using internal::FormatVector;
using internal::N;
using poincare::internal::StrCat;

namespace {

void ValidateGuardOptions(const GuardResetCheckOptions& options, const char* function) {
  std::string why;
  POINCARE_THROW_UNLESS(options.simulator.IsValid(&why), function, ": invalid options: ", why);
  POINCARE_THROW_UNLESS(options.max_time_sec > 0.0 && options.retrigger_window_sec >= 0.0 &&
                            options.crossing_tolerance >= 0.0,
                        function, ": invalid options: need max_time_sec > 0, "
                        "retrigger_window_sec >= 0 and crossing_tolerance >= 0.");
}

const Guard& ResolveResetGuard(const System& system, std::string_view guard, const char* function,
                               internal::NamedItem* item) {
  *item = internal::FindItem(system, internal::ItemKind::kGuard, guard, function);
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  const Guard& g = leaves[item->leaf]->get_guard(item->index);
  POINCARE_THROW_UNLESS(g.has_reset(), function, ": ", g.GetDescription(),
                        " has no reset (it is a witness); there is no reset to check.");
  return g;
}

// The sign of g on the side a crossing comes from: +1, -1, or 0 if it cannot be told.
int PreCrossingSign(const System& system, const Context& crossing, const Guard& guard, int leaf) {
  if (guard.get_direction() == CrossingDirection::kFalling) return +1;
  if (guard.get_direction() == CrossingDirection::kRising) return -1;
  // Step back along the flow: g(x - delta f(x), t - delta).
  Eigen::VectorXd xdot;
  system.CalcTimeDerivatives(crossing, &xdot);
  for (double delta : {1e-6, 1e-4, 1e-2}) {
    std::unique_ptr<Context> back = crossing.Clone();
    back->SetTime(crossing.get_time() - delta);
    back->SetContinuousStateVector(crossing.CopyContinuousStateVector() - delta * xdot);
    const double g = guard.Evaluate(back->get_leaf_context(leaf));
    if (g > 0.0) return +1;
    if (g < 0.0) return -1;
  }
  return 0;
}

enum class GuardCheckOutcome { kPassed, kFailed, kDidNotCross };

GuardCheckOutcome CheckResetAt(const System& system, const Context& crossing,
                               const Guard& guard, const internal::NamedItem& item,
                               const GuardResetCheckOptions& options, const char* function,
                               bool from_simulation, std::string* message) {
  const std::string where = guard.GetDescription();
  const double g_before = guard.Evaluate(crossing.get_leaf_context(item.leaf));
  if (!from_simulation && !(std::abs(g_before) <= options.crossing_tolerance)) {
    *message = StrCat(function, ": the given context is not at a crossing of ", where,
                      ": g = ", N(g_before), " but a crossing needs |g| <= crossing_tolerance = ",
                      N(options.crossing_tolerance), ". Give a context on the guard's surface, "
                      "or use CheckGuardReset() to find the crossing by simulation.");
    return GuardCheckOutcome::kFailed;
  }
  const int pre = PreCrossingSign(system, crossing, guard, item.leaf);
  if (pre == 0) {
    *message = StrCat(function, ": cannot tell which side of ", where,
                      " (direction both) the flow comes from at t = ", N(crossing.get_time()),
                      " s: g does not change along the flow there. Check the reset at a "
                      "transversal crossing.");
    return GuardCheckOutcome::kFailed;
  }
  std::unique_ptr<Context> after = crossing.Clone();
  guard.ApplyReset(&after->GetMutableLeafContext(item.leaf));
  const double g_after = guard.Evaluate(after->get_leaf_context(item.leaf));
  const double band = options.simulator.guard_rearm_band;
  const std::string side = StrCat(to_string(guard.get_direction()),
                                  " guard: the pre-crossing side is g ", pre > 0 ? "> 0" : "< 0");
  const std::string values = StrCat("g = ", N(g_after), " after the reset, ", N(g_before),
                                    " before it, at t = ", N(crossing.get_time()), " s");
  if (pre * g_after > 0.0 && std::abs(g_after) <= band) {
    *message = StrCat(
        function, ": the reset of ", where, " lands on the pre-crossing side of the guard within "
        "the re-arm band: ", values, " (", side, "; SimulatorOptions::guard_rearm_band = ",
        N(band), "). The simulator disarms the guard until |g| > ", N(band),
        ", so a crossing that follows at once is missed. State before the reset: ",
        FormatVector(crossing.CopyContinuousStateVector()), ", after: ",
        FormatVector(after->CopyContinuousStateVector()),
        ". Fix: make the reset land on the surface or the far side (g ", pre > 0 ? "<=" : ">=",
        " 0), or clearly outside the band.");
    return GuardCheckOutcome::kFailed;
  }
  if (options.retrigger_window_sec > 0.0) {
    Simulator simulator(system, after->Clone(), options.simulator);
    simulator.StopAtGuard(item.full_name, 1, true);
    const SimulatorStatus status =
        simulator.AdvanceTo(after->get_time() + options.retrigger_window_sec);
    if (status.reason() == SimulatorStatus::Reason::kReachedGuard) {
      *message = StrCat(
          function, ": ", where, " fires again ", N(status.time_sec() - after->get_time()),
          " s after its reset, within the re-trigger window of ", N(options.retrigger_window_sec),
          " s: ", values, " (", side, "); the state after the reset, ",
          FormatVector(after->CopyContinuousStateVector()),
          ", flows straight back across the surface. Fix: the reset must send the state away "
          "from the surface (for an impact, reverse the normal velocity).");
      return GuardCheckOutcome::kFailed;
    }
    if (!status.succeeded()) {
      *message = StrCat(function, ": the simulation after the reset of ", where,
                        " stopped: ", status.FormatMessage());
      return GuardCheckOutcome::kFailed;
    }
  }
  *message = StrCat(function, ": the reset of ", where, " is consistent: ", values, " (", side,
                    ").");
  return GuardCheckOutcome::kPassed;
}

GuardCheckOutcome SimulateAndCheckReset(const System& system, const Context& context,
                                        const Guard& guard, const internal::NamedItem& item,
                                        const GuardResetCheckOptions& options,
                                        const char* function, std::string* message) {
  Simulator simulator(system, context.Clone(), options.simulator);
  simulator.StopAtGuard(item.full_name, 1, /*apply_reset=*/false);
  const SimulatorStatus status = simulator.AdvanceTo(context.get_time() + options.max_time_sec);
  if (status.reason() != SimulatorStatus::Reason::kReachedGuard) {
    *message = StrCat(function, ": ", guard.GetDescription(), " did not cross within ",
                      N(options.max_time_sec), " s of t = ", N(context.get_time()),
                      " s, so its reset was not checked (the run: ", status.FormatMessage(),
                      "). Start from a context from which it crosses, raise max_time_sec, or "
                      "give the crossing to CheckGuardResetAtCrossing().");
    return status.succeeded() ? GuardCheckOutcome::kDidNotCross : GuardCheckOutcome::kFailed;
  }
  return CheckResetAt(system, simulator.get_context(), guard, item, options, function, true,
                      message);
}

// The result of the check of one guard: `check` gives the outcome and sets its message; a
// throw inside it is a failure that names the guard.
AssertionResult ResultOf(const Guard& guard, const char* function,
                         const std::function<GuardCheckOutcome(std::string* message)>& check) {
  std::string message;
  GuardCheckOutcome outcome;
  try {
    outcome = check(&message);
  } catch (const std::exception& e) {
    return AssertionFailure() << function << ": checking " << guard.GetDescription()
                              << " threw: " << e.what();
  }
  if (outcome == GuardCheckOutcome::kPassed) return AssertionSuccess() << message;
  return AssertionFailure() << message;
}

}  // namespace

AssertionResult CheckGuardReset(const System& system, const Context& context,
                                std::string_view guard, const GuardResetCheckOptions& options) {
  const char* function = "CheckGuardReset()";
  system.ValidateContext(context, function);
  ValidateGuardOptions(options, function);
  internal::NamedItem item;
  const Guard& g = ResolveResetGuard(system, guard, function, &item);
  return ResultOf(g, function, [&](std::string* message) {
    return SimulateAndCheckReset(system, context, g, item, options, function, message);
  });
}

AssertionResult CheckGuardResetAtCrossing(const System& system, const Context& crossing,
                                          std::string_view guard,
                                          const GuardResetCheckOptions& options) {
  const char* function = "CheckGuardResetAtCrossing()";
  system.ValidateContext(crossing, function);
  ValidateGuardOptions(options, function);
  internal::NamedItem item;
  const Guard& g = ResolveResetGuard(system, guard, function, &item);
  return ResultOf(g, function, [&](std::string* message) {
    return CheckResetAt(system, crossing, g, item, options, function, false, message);
  });
}

AssertionResult CheckAllGuardResets(const System& system, const Context& context,
                                    const GuardResetCheckOptions& options) {
  const char* function = "CheckAllGuardResets()";
  system.ValidateContext(context, function);
  ValidateGuardOptions(options, function);
  std::vector<const LeafSystem*> leaves;
  system.GetLeafSystems(&leaves);
  std::vector<std::string> failures, passed, not_crossed;
  for (const internal::NamedItem& item : internal::ListItems(system, internal::ItemKind::kGuard)) {
    const Guard& g = leaves[item.leaf]->get_guard(item.index);
    if (!g.has_reset()) continue;
    std::string message;
    GuardCheckOutcome outcome;
    try {
      outcome = SimulateAndCheckReset(system, context, g, item, options, function, &message);
    } catch (const std::exception& e) {
      outcome = GuardCheckOutcome::kFailed;
      message = StrCat(function, ": checking ", g.GetDescription(), " threw: ", e.what());
    }
    if (outcome == GuardCheckOutcome::kFailed) failures.push_back(message);
    if (outcome == GuardCheckOutcome::kPassed) passed.push_back(item.full_name);
    if (outcome == GuardCheckOutcome::kDidNotCross) not_crossed.push_back(item.full_name);
  }
  if (!failures.empty()) {
    AssertionResult failure = AssertionFailure();
    for (size_t k = 0; k < failures.size(); ++k) failure << (k > 0 ? "\n" : "") << failures[k];
    return failure;
  }
  AssertionResult success = AssertionSuccess();
  success << function << ": system '" << system.GetPathName() << "': the resets of "
          << QuoteNames(passed) << " are consistent.";
  if (!not_crossed.empty())
    success << "\nInformation: " << QuoteNames(not_crossed) << " did not cross within "
            << N(options.max_time_sec) << " s and were not checked.";
  return success;
}

}  // namespace poincare::testing
