#include "poincare/analysis/parameter_sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <sstream>

#include "poincare/analysis/parallel_for.h"
#include "poincare/analysis/system_paths.h"
#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/output_file.h"

namespace poincare {

std::vector<double> SweepAxis::Linspace(double start, double stop, int count) {
  POINCARE_THROW_UNLESS(count >= 1, "SweepAxis::Linspace(): count must be >= 1; it is ", count,
                        ".");
  POINCARE_THROW_UNLESS(std::isfinite(start) && std::isfinite(stop),
                        "SweepAxis::Linspace(): the bounds must be finite; they are ", start,
                        " and ", stop, ".");
  std::vector<double> values(count);
  for (int i = 0; i < count; ++i)
    values[i] = count == 1 ? start : start + (stop - start) * i / (count - 1);
  return values;
}

bool ParameterSweepOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string message) {
    if (why != nullptr) *why = "ParameterSweepOptions::" + std::move(message);
    return false;
  };
  if (axes.empty()) return fail("axes is empty; add at least one SweepAxis.");
  double num_points = 1.0;  // in double: four axes of 1e5 values overflow a long long
  for (const SweepAxis& axis : axes) num_points *= static_cast<double>(axis.values.size());
  if (num_points > 1e12)
    return fail(internal::StrCat("axes make a grid of ", num_points, " points; at most 1e12."));
  for (const SweepAxis& axis : axes) {
    if (axis.values.empty()) return fail("axis '" + axis.name + "' has no values.");
    for (double v : axis.values)
      if (!std::isfinite(v)) return fail("axis '" + axis.name + "' has a value that is not finite.");
  }
  if (num_threads < 0)
    return fail(internal::StrCat("num_threads must be >= 0 (0: all cores); it is ", num_threads,
                                 "."));
  if (mode == SweepMode::kSimulation) {
    if (!(duration_sec > 0.0) || !std::isfinite(duration_sec))
      return fail(internal::StrCat("duration_sec must be > 0 and finite; it is ", duration_sec,
                                   "."));
    std::string simulator_why;
    if (!simulator.IsValid(&simulator_why)) return fail("simulator: " + simulator_why);
  } else {
    std::string finder_why;
    if (!finder.IsValid(&finder_why)) return fail("finder: " + finder_why);
  }
  return true;
}

namespace {

// Applies grid point `values` to `context`.
using Setter = std::function<void(double, Context*)>;

std::vector<Setter> MakeSetters(const System& system, const std::vector<SweepAxis>& axes) {
  std::vector<Setter> setters;
  for (const SweepAxis& axis : axes) {
    if (axis.apply) {
      setters.push_back(axis.apply);
      continue;
    }
    const ParameterLocator p = FindNumericParameter(system, axis.name);
    setters.push_back([p](double value, Context* context) {
      LeafContext& leaf = context->GetMutableLeafContext(p.leaf.leaf_index);
      Eigen::VectorXd v = leaf.get_numeric_parameter(p.parameter_index);
      v[p.element] = value;
      leaf.SetNumericParameter(p.parameter_index, v);
    });
  }
  return setters;
}

std::string CsvEscape(const std::string& text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out + "\"";
}

}  // namespace

ParameterSweepResult SweepParameters(const System& system, const Context& template_context,
                                     const ParameterSweepOptions& options) {
  ParameterSweepResult result;
  result.mode = options.mode;
  const auto wall_start = std::chrono::steady_clock::now();
  std::string why;
  POINCARE_THROW_UNLESS(options.IsValid(&why), "SweepParameters(): ", why);
  system.ValidateContext(template_context, "SweepParameters()");
  std::vector<Setter> setters;
  try {
    setters = MakeSetters(system, options.axes);
  } catch (const std::exception&) {
    internal::RethrowWithContext("SweepParameters()");
  }
  for (const SweepAxis& axis : options.axes) result.axis_names.push_back(axis.name);
  if (options.mode == SweepMode::kSimulation) result.state_names = GetContinuousStateNames(system);

  // The grid, last axis fastest.
  long long total = 1;
  for (const SweepAxis& axis : options.axes) total *= static_cast<long long>(axis.values.size());
  result.points.resize(total);
  for (long long k = 0; k < total; ++k) {
    long long rest = k;
    std::vector<double> values(options.axes.size());
    for (int a = static_cast<int>(options.axes.size()) - 1; a >= 0; --a) {
      const long long n = static_cast<long long>(options.axes[a].values.size());
      values[a] = options.axes[a].values[rest % n];
      rest /= n;
    }
    result.points[k].values = std::move(values);
  }

  const int threads = internal::InParallelWork()
                          ? 1
                          : internal::ResolveThreadCount(options.num_threads, total);
  result.num_threads = threads;

  // The cycle context of each converged point (for the repair passes below).
  std::vector<std::unique_ptr<Context>> cycles(total);
  // Solves grid point k, starting from (and updating) the previous cycle.
  auto stop_requested = [&options]() {
    return options.stop != nullptr && options.stop->load(std::memory_order_relaxed);
  };
  auto solve_point = [&](long long k, std::unique_ptr<Context>* previous_cycle,
                         Eigen::VectorXd* previous_point) {
    if (stop_requested()) return;
    SweepPoint& point = result.points[k];
    point.computed = true;
    try {
      if (options.mode == SweepMode::kSimulation) {
        std::unique_ptr<Context> context = template_context.Clone();
        for (size_t a = 0; a < setters.size(); ++a) setters[a](point.values[a], context.get());
        Simulator simulator(system, std::move(context), options.simulator);
        const double t_end = simulator.get_context().get_time() + options.duration_sec;
        const SimulatorStatus status = simulator.AdvanceTo(t_end);
        point.succeeded = status.reason() == SimulatorStatus::Reason::kReachedEndTime;
        point.message = status.FormatMessage();
        point.end_time_sec = status.time_sec();
        point.final_state = simulator.get_context().CopyContinuousStateVector();
        return;
      }
      const bool from_previous = options.continuation && *previous_cycle;
      LimitCycleFinderOptions finder = options.finder;
      std::unique_ptr<Context> context;
      if (from_previous) {
        context = (*previous_cycle)->Clone();
        finder.template_on_section = true;
        finder.warmup_crossings = 0;
        finder.initial_guess = *previous_point;
      } else {
        context = template_context.Clone();
      }
      for (size_t a = 0; a < setters.size(); ++a) setters[a](point.values[a], context.get());
      std::unique_ptr<Context> cycle;
      point.summary = FindLimitCycle(system, *context, finder, &cycle);
      if (!point.summary.converged && from_previous) {
        // The branch may have ended or moved; try again from the template.
        std::unique_ptr<Context> fresh = template_context.Clone();
        for (size_t a = 0; a < setters.size(); ++a) setters[a](point.values[a], fresh.get());
        LimitCycleSummary retry = FindLimitCycle(system, *fresh, options.finder, &cycle);
        retry.num_simulations += std::max(0, point.summary.num_simulations);
        point.summary = std::move(retry);
      }
      point.succeeded = point.summary.converged;
      point.message = point.summary.message;
      if (point.summary.converged && cycle) {
        cycles[k] = cycle->Clone();
        *previous_cycle = std::move(cycle);
        *previous_point = point.summary.fixed_point;
      } else {
        previous_cycle->reset();
      }
    } catch (const std::exception& e) {
      point.succeeded = false;
      point.message = std::string("SweepParameters(): ") + e.what();
      point.summary.message = point.message;
      previous_cycle->reset();
    }
  };

  // With continuation on several threads, the grid's first point is solved first and every
  // chunk of the rest starts from its cycle (rather than from the template).
  std::unique_ptr<Context> seed_cycle;
  Eigen::VectorXd seed_point;
  long long first = 0;
  if (threads > 1 && options.continuation && options.mode == SweepMode::kLimitCycle) {
    solve_point(0, &seed_cycle, &seed_point);
    first = 1;
  }
  auto run_chunk = [&](long long begin, long long end) {
    std::unique_ptr<Context> previous_cycle = seed_cycle ? seed_cycle->Clone() : nullptr;
    Eigen::VectorXd previous_point = seed_point;
    for (long long k = begin; k < end; ++k) solve_point(k, &previous_cycle, &previous_point);
  };
  internal::ParallelFor(threads, threads, [&](long long t) {
    run_chunk(first + (total - first) * t / threads, first + (total - first) * (t + 1) / threads);
  });
  // Repair: a point that failed next to a converged neighbour (a chunk that started badly, the
  // points before the first cycle found) is solved again from the neighbour's cycle, forwards
  // and then backwards, one at a time.
  if (options.continuation && options.mode == SweepMode::kLimitCycle && !stop_requested()) {
    auto repair = [&](long long k, long long from) {
      if (result.points[k].summary.converged || !cycles[from]) return;
      std::unique_ptr<Context> cycle = cycles[from]->Clone();
      Eigen::VectorXd point = result.points[from].summary.fixed_point;
      const int earlier = std::max(0, result.points[k].summary.num_simulations);
      solve_point(k, &cycle, &point);
      result.points[k].summary.num_simulations += earlier;
    };
    for (long long k = 1; k < total; ++k) repair(k, k - 1);
    for (long long k = total - 2; k >= 0; --k) repair(k, k + 1);
  }
  for (const SweepPoint& p : result.points)
    if (options.mode == SweepMode::kLimitCycle && result.state_names.empty() &&
        !p.summary.coordinate_names.empty())
      result.state_names = p.summary.coordinate_names;
  result.stopped = result.num_computed() < total;
  result.wall_time_sec =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

long long ParameterSweepResult::num_computed() const {
  return std::count_if(points.begin(), points.end(), [](const SweepPoint& p) { return p.computed; });
}

std::string ParameterSweepResult::ToCsv() const {
  std::ostringstream out;
  out.precision(17);
  for (const std::string& a : axis_names) out << a << ",";
  int num_multipliers = 0;
  if (mode == SweepMode::kLimitCycle) {
    for (const SweepPoint& p : points)
      num_multipliers = std::max(num_multipliers, static_cast<int>(p.summary.multipliers.size()));
    out << "converged,termination,period_sec,residual_norm,spectral_radius,stable,iterations,"
           "simulations";
    for (int i = 1; i <= num_multipliers; ++i) out << ",mu" << i << "_re,mu" << i << "_im,mu" << i << "_abs";
    for (const std::string& n : state_names) out << "," << n;
  } else {
    out << "succeeded,end_time_sec";
    for (const std::string& n : state_names) out << "," << n;
  }
  out << ",message\n";
  for (const SweepPoint& p : points) {
    if (!p.computed) continue;
    for (double v : p.values) out << v << ",";
    if (mode == SweepMode::kLimitCycle) {
      const LimitCycleSummary& s = p.summary;
      const bool cycle = s.converged || s.termination_type == LimitCycleTermination::kUnstable;
      out << (s.converged ? 1 : 0) << "," << to_string(s.termination_type) << ",";
      if (cycle) {
        out << s.period_sec << "," << s.residual_norm << "," << s.spectral_radius << ","
            << (s.is_stable() ? 1 : 0);
      } else {
        out << ",," << ",";
      }
      out << "," << s.num_iterations << "," << s.num_simulations;
      for (int i = 0; i < num_multipliers; ++i) {
        if (cycle && i < s.multipliers.size()) {
          out << "," << s.multipliers[i].real() << "," << s.multipliers[i].imag() << ","
              << std::abs(s.multipliers[i]);
        } else {
          out << ",,,";
        }
      }
      for (size_t i = 0; i < state_names.size(); ++i) {
        out << ",";
        if (cycle && static_cast<int>(i) < s.fixed_point.size()) out << s.fixed_point[i];
      }
      out << "," << CsvEscape(s.message) << "\n";
    } else {
      out << (p.succeeded ? 1 : 0) << "," << p.end_time_sec;
      for (size_t i = 0; i < state_names.size(); ++i) {
        out << ",";
        if (static_cast<int>(i) < p.final_state.size()) out << p.final_state[i];
      }
      out << "," << CsvEscape(p.message) << "\n";
    }
  }
  return out.str();
}

void ParameterSweepResult::WriteCsv(const std::string& path) const {
  WriteTextFile(path, ToCsv(), "ParameterSweepResult::WriteCsv()");
}

}  // namespace poincare
