#include "poincare/analysis/basin_sampler.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <random>
#include <sstream>

#include "poincare/analysis/parallel_for.h"
#include "poincare/framework/error.h"
#include "poincare/framework/output_file.h"

namespace poincare {

bool BasinSamplerOptions::IsValid(std::string* why) const {
  auto fail = [why](std::string message) {
    if (why != nullptr) *why = "BasinSamplerOptions::" + std::move(message);
    return false;
  };
  if (section.is_empty()) return fail("section is not set.");
  if (num_random_samples < 0)
    return fail(internal::StrCat("num_random_samples must be >= 0; it is ", num_random_samples, "."));
  if (num_random_samples > 0) {
    const int n = static_cast<int>(random_coordinates.size());
    if (n == 0 || random_lower.size() != n || random_upper.size() != n)
      return fail(internal::StrCat("random sampling needs random_coordinates and bounds of the "
                                   "same size; they have ", n, ", ", random_lower.size(), " and ",
                                   random_upper.size(), " elements."));
    for (int i = 0; i < n; ++i)
      if (!(random_lower[i] <= random_upper[i]))
        return fail(internal::StrCat("random_lower[", i, "] = ", random_lower[i],
                                     " is above random_upper[", i, "] = ", random_upper[i], "."));
  } else if (grid.empty()) {
    return fail("neither a grid nor random samples are given.");
  }
  for (const Axis& axis : grid)
    if (axis.values.empty()) return fail(internal::StrCat("grid axis of coordinate ", axis.coordinate, " has no values."));
  if (!(tolerance > 0.0)) return fail(internal::StrCat("tolerance must be > 0; it is ", tolerance, "."));
  if (max_crossings < 1)
    return fail(internal::StrCat("max_crossings must be >= 1; it is ", max_crossings, "."));
  if (num_threads < 0) return fail(internal::StrCat("num_threads must be >= 0; it is ", num_threads, "."));
  return true;
}

namespace {
BasinSamplerOptions Checked(BasinSamplerOptions options) {
  std::string why;
  POINCARE_THROW_UNLESS(options.IsValid(&why), "BasinSampler::BasinSampler(): ", why);
  options.map_options.crossings = 1;
  return options;
}
}  // namespace

BasinSampler::BasinSampler(const System& system, BasinSamplerOptions options)
    : system_(&system),
      options_(Checked(std::move(options))),
      map_(system, options_.section, options_.map_options) {
  const int n = map_.from_chart().size();
  auto check = [&](int coordinate, const char* what) {
    POINCARE_THROW_UNLESS(coordinate >= 0 && coordinate < n, "BasinSampler::BasinSampler(): ",
                          what, " coordinate ", coordinate, " is out of range; the section has ",
                          n, " coordinates.");
  };
  for (const auto& axis : options_.grid) check(axis.coordinate, "grid");
  for (int c : options_.random_coordinates) check(c, "random");
  for (const Eigen::VectorXd& cycle : options_.cycles)
    POINCARE_THROW_UNLESS(cycle.size() == n, "BasinSampler::BasinSampler(): a cycle has ",
                          cycle.size(), " coordinates but the section has ", n, ".");
  POINCARE_THROW_UNLESS(options_.base_point.size() == 0 || options_.base_point.size() == n,
                        "BasinSampler::BasinSampler(): base_point has ",
                        options_.base_point.size(), " coordinates but the section has ", n, ".");
}

BasinResult BasinSampler::Sample(const Context& template_context) const {
  BasinResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  const SectionChart& chart = map_.from_chart();
  result.coordinate_names = chart.GetCoordinateNames();
  system_->ValidateContext(template_context, "BasinSampler::Sample()");
  const Eigen::VectorXd base = options_.base_point.size() > 0
                                   ? options_.base_point
                                   : chart.CalcCoordinates(template_context);
  // The starts.
  std::vector<Eigen::VectorXd> starts;
  if (options_.num_random_samples > 0) {
    std::mt19937_64 rng(options_.seed);
    for (int s = 0; s < options_.num_random_samples; ++s) {
      Eigen::VectorXd x = base;
      for (size_t i = 0; i < options_.random_coordinates.size(); ++i) {
        std::uniform_real_distribution<double> u(options_.random_lower[i], options_.random_upper[i]);
        x[options_.random_coordinates[i]] = u(rng);
      }
      starts.push_back(x);
    }
  } else {
    long long total = 1;
    for (const auto& axis : options_.grid) total *= static_cast<long long>(axis.values.size());
    for (long long k = 0; k < total; ++k) {
      Eigen::VectorXd x = base;
      long long rest = k;
      for (int a = static_cast<int>(options_.grid.size()) - 1; a >= 0; --a) {
        const long long n = static_cast<long long>(options_.grid[a].values.size());
        x[options_.grid[a].coordinate] = options_.grid[a].values[rest % n];
        rest /= n;
      }
      starts.push_back(x);
    }
  }
  result.samples.resize(starts.size());
  const int total = static_cast<int>(starts.size());
  const int threads = internal::InParallelWork()
                          ? 1
                          : internal::ResolveThreadCount(options_.num_threads, total);
  result.num_threads = threads;

  auto run = [&](int k) {
    if (options_.stop != nullptr && options_.stop->load(std::memory_order_relaxed)) return;
    BasinSample& sample = result.samples[k];
    sample.computed = true;
    sample.start = starts[k];
    sample.end = starts[k];
    try {
      std::unique_ptr<Context> context = chart.MakeContext(template_context, starts[k]);
      const double t0 = context->get_time();
      for (int c = 0; c < options_.max_crossings; ++c) {
        ReturnMapResult r = map_.CalcFromContext(*context);
        if (!r.succeeded()) {
          sample.cycle = BasinSample::kNoReturn;
          sample.message = r.message;
          return;
        }
        sample.end = r.point;
        sample.crossings = c + 1;
        sample.time_sec = r.context->get_time() - t0;
        context = std::move(r.context);
        for (int j = 0; j < static_cast<int>(options_.cycles.size()); ++j)
          if (chart.Difference(r.point, options_.cycles[j]).norm() <= options_.tolerance) {
            sample.cycle = j;
            sample.message = internal::StrCat("reached cycle ", j, " after ", c + 1, " crossings.");
            return;
          }
      }
      sample.cycle = BasinSample::kNone;
      sample.message = internal::StrCat("no known cycle within ", options_.max_crossings,
                                        " crossings.");
    } catch (const std::exception& e) {
      sample.cycle = BasinSample::kNoReturn;
      sample.message = std::string("BasinSampler::Sample(): ") + e.what();
    }
  };
  internal::ParallelFor(total, threads, [&](long long k) { run(static_cast<int>(k)); });
  result.counts.assign(options_.cycles.size(), 0);
  for (const BasinSample& s : result.samples) {
    if (!s.computed) {
      result.stopped = true;
      continue;
    }
    if (s.cycle >= 0) ++result.counts[s.cycle];
    if (s.cycle == BasinSample::kNone) ++result.num_none;
    if (s.cycle == BasinSample::kNoReturn) ++result.num_no_return;
  }
  result.wall_time_sec =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

std::string BasinResult::ToCsv() const {
  std::ostringstream out;
  out.precision(17);
  for (const std::string& n : coordinate_names) out << "start:" << n << ",";
  out << "cycle,crossings,time_sec";
  for (const std::string& n : coordinate_names) out << ",end:" << n;
  out << ",message\n";
  for (const BasinSample& s : samples) {
    if (!s.computed) continue;
    for (int i = 0; i < s.start.size(); ++i) out << s.start[i] << ",";
    out << s.cycle << "," << s.crossings << "," << s.time_sec;
    for (int i = 0; i < s.end.size(); ++i) out << "," << s.end[i];
    std::string message = s.message;
    std::replace(message.begin(), message.end(), '"', '\'');
    out << ",\"" << message << "\"\n";
  }
  return out.str();
}

void BasinResult::WriteCsv(const std::string& path) const {
  WriteTextFile(path, ToCsv(), "BasinResult::WriteCsv()");
}

}  // namespace poincare
