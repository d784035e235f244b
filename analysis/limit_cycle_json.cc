#include "poincare/analysis/limit_cycle_json.h"

#include <string>

#include <Eigen/Core>

namespace poincare {

JsonValue MultiplierToJson(const std::complex<double>& multiplier) {
  return JsonValue::Object().Set("re", multiplier.real()).Set("im", multiplier.imag());
}

JsonValue LimitCycleSummaryToJson(const LimitCycleSummary& s) {
  JsonValue out = JsonValue::Object();
  out.Set("converged", s.converged)
      .Set("termination", to_string(s.termination_type))
      .Set("message", s.message)
      .Set("period", s.period_sec >= 0.0 ? JsonValue(s.period_sec) : JsonValue());
  JsonValue names = JsonValue::Array();
  for (const std::string& n : s.coordinate_names) names.Append(n);
  out.Set("coordinate_names", names);
  out.Set("fixed_point", s.fixed_point.size() > 0 ? JsonValue(s.fixed_point) : JsonValue::Array());
  JsonValue multipliers = JsonValue::Array();
  for (int i = 0; i < s.multipliers.size(); ++i) multipliers.Append(MultiplierToJson(s.multipliers[i]));
  out.Set("multipliers", multipliers)
      .Set("spectral_radius", s.spectral_radius >= 0.0 ? JsonValue(s.spectral_radius) : JsonValue())
      .Set("stable", s.is_stable())
      .Set("iterations", s.num_iterations)
      .Set("simulations", s.num_simulations)
      .Set("residual_norm", s.residual_norm >= 0.0 ? JsonValue(s.residual_norm) : JsonValue())
      .Set("jacobian", to_string(s.jacobian_method))
      .Set("smooth", s.is_smooth);
  JsonValue rows = JsonValue::Array();
  for (int r = 0; r < s.return_map_jacobian.rows(); ++r)
    rows.Append(JsonValue(Eigen::VectorXd(s.return_map_jacobian.row(r).transpose())));
  out.Set("return_map_jacobian", rows);
  if (s.monodromy_matrix.size() > 0) {
    JsonValue floquet = JsonValue::Array();
    for (int i = 0; i < s.floquet_multipliers.size(); ++i)
      floquet.Append(MultiplierToJson(s.floquet_multipliers[i]));
    out.Set("floquet_multipliers", floquet)
        .Set("trivial_multiplier", MultiplierToJson(s.trivial_multiplier));
  }
  return out;
}

}  // namespace poincare
