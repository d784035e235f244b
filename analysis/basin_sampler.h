#pragma once
/// @file
/// BasinSampler: which limit cycle (if any) the orbits from many initial states converge to.
///
/// Initial states are points on a Poincaré section (poincare_section.h): a base point with
/// some coordinates replaced by the values of a grid (the Cartesian product of the axes) or by
/// uniform random values in a box. Each is written into a copy of a template context on the
/// section, and the return map is iterated (each crossing continues from the full context of
/// the previous one) until the point comes within `tolerance` of one of the known cycles'
/// fixed points (section coordinates, e.g. FindLimitCycle()'s fixed_point), or
/// max_crossings have passed, or the orbit stops returning. Distances use the section's
/// coordinate differences (periodic coordinates wrap).
///
/// Samples run in parallel on num_threads threads, one context each; the system is shared.
/// Random samples are drawn from one std::mt19937_64 seeded with `seed` before the threads
/// start, so results do not depend on the number of threads.
///
/// Cost: up to max_crossings return-map evaluations per sample. Units: SI.

#include <atomic>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/return_map.h"

namespace poincare {

struct BasinSamplerOptions {
  /// The section where initial states are placed and convergence is judged.
  PoincareSection section;
  /// The base point; empty: the template context's own coordinates.
  Eigen::VectorXd base_point;
  /// A grid: coordinate index and its values (the Cartesian product, last axis fastest).
  struct Axis {
    int coordinate = 0;
    std::vector<double> values{};
  };
  std::vector<Axis> grid;
  /// Random sampling instead of a grid when > 0: the coordinates listed in `random_coordinates`
  /// drawn uniformly from [random_lower, random_upper] (one bound per listed coordinate).
  int num_random_samples = 0;
  std::vector<int> random_coordinates;
  Eigen::VectorXd random_lower;
  Eigen::VectorXd random_upper;
  unsigned long long seed = 1;
  /// The known cycles' fixed points on the section.
  std::vector<Eigen::VectorXd> cycles;
  /// A sample has converged to cycle c when |point - cycles[c]|_2 <= tolerance.
  double tolerance = 1e-6;
  /// At most this many crossings per sample.
  int max_crossings = 200;
  /// Settings of each return (crossings is forced to 1).
  ReturnMapOptions map_options{};
  /// Threads; 0: std::thread::hardware_concurrency(). Inside another tool's parallel work
  /// (parallel_for.h), 1.
  int num_threads = 0;
  /// Optional: when it becomes true (a signal handler may set it), no further sample is
  /// started; the samples in progress finish, and the result has `stopped` set and keeps
  /// every sample computed so far (BasinSample::computed). Not owned.
  const std::atomic<bool>* stop = nullptr;

  bool IsValid(std::string* why) const;
};

/// The outcome of one sample.
struct BasinSample {
  /// The cycle index reached, or one of these.
  static constexpr int kNone = -1;     ///< No known cycle within max_crossings.
  static constexpr int kNoReturn = -2; ///< The orbit stopped returning (or a run failed).
  /// False for a sample the sampler did not reach (it was stopped first).
  bool computed = false;
  Eigen::VectorXd start;
  Eigen::VectorXd end;  ///< The last point on the section.
  int cycle = kNone;
  int crossings = 0;
  double time_sec = 0.0;  ///< Simulated time to `end` [s].
  std::string message;
};

struct BasinResult {
  std::vector<std::string> coordinate_names;
  std::vector<BasinSample> samples;
  /// counts[c] samples reached cycle c; num_none reached none, num_no_return stopped
  /// returning.
  std::vector<int> counts;
  int num_none = 0;
  int num_no_return = 0;
  int num_threads = 0;
  double wall_time_sec = -1.0;
  /// The sampling was stopped (BasinSamplerOptions::stop) before every sample was computed;
  /// the counts are of the computed samples.
  bool stopped = false;

  /// Columns: start coordinates, cycle, crossings, time_sec, end coordinates, message; one
  /// row per computed sample.
  std::string ToCsv() const;
  /// Writes ToCsv() through an OutputFile (a failed write leaves no partial file).
  /// @throws std::exception if the file cannot be written completely.
  void WriteCsv(const std::string& path) const;
};

class BasinSampler {
 public:
  /// @throws std::exception if the options are invalid or the section does not bind to
  ///         `system` (the message says which).
  BasinSampler(const System& system, BasinSamplerOptions options);

  /// Samples from `template_context`, a context on the section. The outcome of each sample
  /// (a cycle reached, none, a run that fails or throws) is in the sample.
  /// @throws std::exception if the template context is not of the system.
  BasinResult Sample(const Context& template_context) const;

  const SectionChart& chart() const { return map_.from_chart(); }

 private:
  const System* system_;
  BasinSamplerOptions options_;
  ReturnMap map_;
};

}  // namespace poincare
