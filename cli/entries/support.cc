#include "poincare/cli/entries/support.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "poincare/analysis/system_paths.h"
#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare::cli::entries {

void ModelBase::SetParameter(const std::string& name, double value, Context* context) const {
  const auto it = targets_.find(name);
  POINCARE_THROW_UNLESS(it != targets_.end(), "parameter '", name,
                        "' cannot be swept; set it with --set instead.");
  for (const Target& t : it->second) {
    const ParameterLocator p = FindNumericParameter(get_system(), t.path);
    LeafContext& leaf = context->GetMutableLeafContext(p.leaf.leaf_index);
    Eigen::VectorXd v = leaf.get_numeric_parameter(p.parameter_index);
    v[p.element] = t.scale * value;
    leaf.SetNumericParameter(p.parameter_index, v);
  }
}

ParameterSpec DurationParameter(double default_sec, int num_logged, double samples_per_second) {
  // Two significant digits, rounded down, so that `list` and the message show the limit.
  double max = MaxLoggedDuration(num_logged, samples_per_second);
  const double scale = std::pow(10.0, std::floor(std::log10(max)) - 1.0);
  max = std::floor(max / scale) * scale;
  return {.name = "duration", .default_value = default_sec,
          .description = "simulate: length of the run [s]", .min = 0.0, .max = max,
          .min_open = true, .sweepable = false};
}

ParameterSpec MapDurationParameter(double default_iterations, int num_logged) {
  ParameterSpec spec = DurationParameter(default_iterations, num_logged, 1.0);
  spec.description = "simulate: number of iterations [s, one per second]";
  return spec;
}

std::vector<ParameterSpec> Concat(std::vector<ParameterSpec> base,
                                  const std::vector<ParameterSpec>& more) {
  base.insert(base.end(), more.begin(), more.end());
  return base;
}

std::string FormatMultipliers(const Eigen::VectorXcd& values) {
  std::ostringstream out;
  out.precision(9);
  for (int i = 0; i < values.size(); ++i) {
    if (i) out << ", ";
    out << values[i].real();
    if (std::abs(values[i].imag()) > 1e-14) out << (values[i].imag() < 0 ? " - " : " + ")
                                                << std::abs(values[i].imag()) << "i";
  }
  return out.str();
}

Eigen::VectorXcd SortedByMagnitude(Eigen::VectorXcd v) {
  std::sort(v.data(), v.data() + v.size(), [](const std::complex<double>& a,
                                              const std::complex<double>& b) {
    return std::abs(a) > std::abs(b) || (std::abs(a) == std::abs(b) && a.imag() > b.imag());
  });
  return v;
}

}  // namespace poincare::cli::entries
