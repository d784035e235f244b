#pragma once
// What the command-line tool's entries (cli/entries/*.cc) share: a model whose sweepable
// parameters are numeric parameters of its system, simulate's `duration` parameter with its
// limit, and the formatting of multipliers for the closed forms the entries report.
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/cli/registry.h"

namespace poincare::cli::entries {

inline constexpr double kPi = std::numbers::pi;

// A model whose sweepable parameters are numeric parameters of its system (one or several
// at once, with a scale: k_s is the coupler's kappa_2 times 2 pi).
class ModelBase : public CliModel {
 public:
  struct Target {
    std::string path;  // "coupler/kappa_2"
    double scale = 1.0;  // the system's value = scale * the tool's value
  };
  void SetParameter(const std::string& name, double value, Context* context) const final;
  double default_duration_sec() const final { return duration_; }

 protected:
  void AddTarget(const std::string& name, std::vector<Target> targets) {
    targets_[name] = std::move(targets);
  }
  double duration_ = 10.0;

 private:
  std::map<std::string, std::vector<Target>> targets_;
};

// simulate's `duration` [s]: at most what keeps the run's log within kMaxLogBytes
// (MaxLoggedDuration(), registry.h) for `num_logged` values at `samples_per_second`, the
// rate the diagram logs at its defaults (measured by each entry: the run's CSV rows over its
// duration).
ParameterSpec DurationParameter(double default_sec, int num_logged, double samples_per_second);
// The same for a map, one sample per iteration.
ParameterSpec MapDurationParameter(double default_iterations, int num_logged);

// `base` followed by `more`.
std::vector<ParameterSpec> Concat(std::vector<ParameterSpec> base,
                                  const std::vector<ParameterSpec>& more);

// Multipliers as text: "0.5 + 0.3i, 0.2".
std::string FormatMultipliers(const Eigen::VectorXcd& values);
// `v` sorted by decreasing modulus (a pair by decreasing imaginary part).
Eigen::VectorXcd SortedByMagnitude(Eigen::VectorXcd v);

}  // namespace poincare::cli::entries
