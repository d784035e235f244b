#include "poincare/testing/determinism_checks.h"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/testing/internal/named_items.h"
#include "poincare/testing/internal/report_format.h"

namespace poincare::testing {

using ::testing::AssertionFailure;
using ::testing::AssertionResult;
using ::testing::AssertionSuccess;
using internal::N;
using poincare::internal::StrCat;

namespace {

struct RunRecord {
  SimulatorStatus status;
  double time = 0.0;
  Eigen::VectorXd x;
  std::vector<std::vector<Eigen::VectorXd>> discrete;
  EventLog events;
};

std::string FirstDifference(const System& system, const RunRecord& a, const RunRecord& b) {
  auto bits = [](double v) { return std::bit_cast<std::uint64_t>(v); };
  auto vector_difference = [&](const Eigen::VectorXd& va, const Eigen::VectorXd& vb,
                               const std::vector<std::string>& names, const std::string& what,
                               std::string* out) {
    if (va.size() != vb.size()) {
      *out = StrCat(what, " has size ", va.size(), " in one run and ", vb.size(), " in the other");
      return true;
    }
    for (Eigen::Index i = 0; i < va.size(); ++i)
      if (bits(va[i]) != bits(vb[i])) {
        *out = StrCat(what, " element ", i,
                      i < static_cast<Eigen::Index>(names.size()) ? " ('" + names[i] + "')" : "",
                      " is ", N(va[i]), " in run A and ", N(vb[i]), " in run B (",
                      va[i] == vb[i] ? "equal values, different bits" : "bits differ", ")");
        return true;
      }
    return false;
  };
  const std::vector<std::string> names = internal::ContinuousStateNames(system);
  std::string d;
  if (a.status.reason() != b.status.reason())
    return StrCat("the runs ended differently: '", a.status.FormatMessage(), "' in run A and '",
                  b.status.FormatMessage(), "' in run B");
  if (bits(a.time) != bits(b.time))
    return StrCat("the final time is ", N(a.time), " s in run A and ", N(b.time), " s in run B");
  const int na = a.events.size(), nb = b.events.size();
  for (int k = 0; k < std::min(na, nb); ++k) {
    const EventRecord& ea = a.events[k];
    const EventRecord& eb = b.events[k];
    const std::string event = StrCat("event ", k, " (guard '", ea.guard_name, "' of '",
                                     ea.system_path, "' at t = ", N(ea.time_sec), " s)");
    if (ea.guard_name != eb.guard_name || ea.system_path != eb.system_path)
      return StrCat(event, " is guard '", eb.guard_name, "' of '", eb.system_path, "' in run B");
    if (bits(ea.time_sec) != bits(eb.time_sec))
      return StrCat(event, " happens at t = ", N(eb.time_sec), " s in run B");
    if (vector_difference(ea.state_before, eb.state_before, names,
                          event + ": the state before the reset,", &d))
      return d;
    if (vector_difference(ea.state_after, eb.state_after, names,
                          event + ": the state after the reset,", &d))
      return d;
  }
  if (na != nb) return StrCat("run A has ", na, " events and run B has ", nb);
  if (vector_difference(a.x, b.x, names, "the final continuous state", &d)) return d;
  for (size_t k = 0; k < a.discrete.size(); ++k)
    for (size_t g = 0; g < a.discrete[k].size(); ++g)
      if (vector_difference(a.discrete[k][g], b.discrete[k][g], {},
                            StrCat("discrete-state group ", g, " of leaf ", k, ","), &d))
        return d;
  return "";
}

// One simulation from a copy of `context`, its caching (and the evaluation plan) on or off.
RunRecord RecordRun(const System& system, const Context& context, double duration_sec,
                    const SimulatorOptions& options, bool caching, bool plan = true) {
  RunRecord record;
  std::unique_ptr<Context> copy = context.Clone();
  copy->set_caching_enabled(caching);
  copy->set_evaluation_plan_enabled(plan);
  Simulator simulator(system, std::move(copy), options);
  record.status = simulator.AdvanceTo(context.get_time() + duration_sec);
  const Context& end = simulator.get_context();
  record.time = end.get_time();
  record.x = end.CopyContinuousStateVector();
  for (int k = 0; k < end.num_leaf_contexts(); ++k)
    record.discrete.push_back(end.get_leaf_context(k).get_discrete_state_groups());
  record.events = simulator.get_event_log();
  return record;
}

}  // namespace

AssertionResult CheckSimulationDeterministic(const System& system, const Context& context,
                                             const DeterminismCheckOptions& options) {
  const char* function = "CheckSimulationDeterministic()";
  system.ValidateContext(context, function);
  std::string why;
  POINCARE_THROW_UNLESS(options.simulator.IsValid(&why), function, ": invalid options: ", why);
  POINCARE_THROW_UNLESS(options.num_runs >= 2 && options.duration_sec >= 0.0, function,
                        ": invalid options: need num_runs >= 2 and duration_sec >= 0; they are ",
                        options.num_runs, " and ", options.duration_sec, ".");
  const std::string where = StrCat("system '", system.GetPathName(), "'");
  std::vector<RunRecord> runs;
  for (int r = 0; r < options.num_runs; ++r) {
    try {
      runs.push_back(RecordRun(system, context, options.duration_sec, options.simulator,
                               context.is_caching_enabled()));
    } catch (const std::exception& e) {
      return AssertionFailure() << function << ": run " << r + 1 << " of " << where
                                << " threw: " << e.what();
    }
  }
  for (int r = 1; r < options.num_runs; ++r) {
    const std::string difference = FirstDifference(system, runs[0], runs[r]);
    if (!difference.empty())
      return AssertionFailure()
             << function << ": runs 1 (A) and " << r + 1 << " (B) of " << where
             << " from one context differ over " << N(options.duration_sec) << " s: "
             << difference
             << ". Look for global or static variables, caches kept in mutable members of the "
                "system, random numbers not seeded from the context, or reads of the wall "
                "clock: every value a system reads must come from its context.";
  }
  return AssertionSuccess() << function << ": " << options.num_runs << " runs of " << where
                            << " agree bit for bit over " << N(options.duration_sec) << " s ("
                            << runs[0].events.size() << " events; "
                            << runs[0].status.FormatMessage() << ")";
}

AssertionResult CheckSameResultsWithoutCaching(const System& system, const Context& context,
                                               const CachingCheckOptions& options) {
  const char* function = "CheckSameResultsWithoutCaching()";
  system.ValidateContext(context, function);
  std::string why;
  POINCARE_THROW_UNLESS(options.simulator.IsValid(&why), function, ": invalid options: ", why);
  POINCARE_THROW_UNLESS(options.duration_sec >= 0.0, function,
                        ": invalid options: need duration_sec >= 0; it is ",
                        options.duration_sec, ".");
  const std::string where = StrCat("system '", system.GetPathName(), "'");
  // A: caching on; B: caching off; C: caching on, the diagram's evaluation plan off.
  RunRecord runs[3];
  const char* const run_names[3] = {"with caching", "without caching",
                                    "without the evaluation plan"};
  for (int r = 0; r < 3; ++r) {
    try {
      runs[r] = RecordRun(system, context, options.duration_sec, options.simulator, r != 1,
                          r != 2);
    } catch (const std::exception& e) {
      return AssertionFailure() << function << ": the run " << run_names[r] << " of " << where
                                << " threw: " << e.what();
    }
  }
  const std::string difference = FirstDifference(system, runs[0], runs[1]);
  if (!difference.empty())
    return AssertionFailure()
           << function << ": " << where << " with caching (A) and without (B) differs over "
           << N(options.duration_sec) << " s: " << difference
           << ". Some cached value is read stale: check that the prerequisites of every "
              "output and cache entry include everything its calculation reads.";
  const std::string plan_difference = FirstDifference(system, runs[0], runs[2]);
  if (!plan_difference.empty())
    return AssertionFailure()
           << function << ": " << where << " with the evaluation plan (A) and without (B) "
           << "differs over " << N(options.duration_sec) << " s: " << plan_difference
           << ". A kernel computes something other than what its system computes on demand.";
  return AssertionSuccess() << function << ": " << where
                            << " agrees bit for bit with and without caching (and without the "
                               "evaluation plan) over "
                            << N(options.duration_sec) << " s (" << runs[0].events.size()
                            << " events; " << runs[0].status.FormatMessage() << ")";
}

}  // namespace poincare::testing
