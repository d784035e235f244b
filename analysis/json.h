#pragma once
/// @file
/// The analysis reports as JSON (nlohmann::ordered_json), opt in: only a program that
/// includes this header needs nlohmann-json (Debian `nlohmann-json3-dev`; link
/// poincare::poincare_json, or nlohmann_json::nlohmann_json). The conversions are found by
/// ADL, so a report converts by assignment:
///
///   #include "poincare/analysis/json.h"
///   nlohmann::ordered_json report = summary;  // a LimitCycleSummary
///   report["diagram"] = "juggler";            // keys keep their insertion order
///   std::cout << poincare::DumpJson(report) << '\n';
///
/// DumpJson() writes the compact text with every number in shortest round-trip form (the
/// form of FormatNumber(): 1, 0.1, 1e-05, 1e+20) and a non-finite number as null.
/// nlohmann's own dump() writes 1.0 and 0.0001 for the same numbers, which changes the text
/// the tools have always printed, so the reports are written with DumpJson().

#include <cmath>
#include <complex>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "poincare/analysis/basin_sampler.h"
#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/analysis/parameter_sweep.h"
#include "poincare/framework/error.h"

namespace poincare {

namespace internal {
inline void DumpJsonTo(const nlohmann::ordered_json& j, std::string* out) {
  using Type = nlohmann::ordered_json::value_t;
  switch (j.type()) {
    case Type::object: {
      out->push_back('{');
      bool first = true;
      for (const auto& [key, value] : j.items()) {
        if (!first) out->push_back(',');
        first = false;
        DumpJsonTo(nlohmann::ordered_json(key), out);
        out->push_back(':');
        DumpJsonTo(value, out);
      }
      out->push_back('}');
      return;
    }
    case Type::array: {
      out->push_back('[');
      for (size_t i = 0; i < j.size(); ++i) {
        if (i > 0) out->push_back(',');
        DumpJsonTo(j[i], out);
      }
      out->push_back(']');
      return;
    }
    case Type::number_float: {
      const double value = j.get<double>();
      *out += std::isfinite(value) ? FormatNumber(value) : std::string("null");
      return;
    }
    default:
      // Strings (escaped; bytes that are not UTF-8 become U+FFFD rather than an exception),
      // integers, booleans and null as nlohmann writes them.
      *out += j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
      return;
  }
}
}  // namespace internal

/// `json` as compact text: numbers in shortest round-trip form, non-finite numbers as null,
/// object keys in insertion order (see the file comment).
inline std::string DumpJson(const nlohmann::ordered_json& json) {
  std::string out;
  internal::DumpJsonTo(json, &out);
  return out;
}

/// A vector as an array of numbers.
inline nlohmann::ordered_json VectorToJson(const Eigen::VectorXd& values) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < values.size(); ++i) out.push_back(values[i]);
  return out;
}

/// A multiplier as the object {"re": ..., "im": ...} used by every report.
inline nlohmann::ordered_json MultiplierToJson(const std::complex<double>& multiplier) {
  return {{"re", multiplier.real()}, {"im", multiplier.imag()}};
}

/// Multipliers as an array of MultiplierToJson().
inline nlohmann::ordered_json MultipliersToJson(const Eigen::VectorXcd& multipliers) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < multipliers.size(); ++i) out.push_back(MultiplierToJson(multipliers[i]));
  return out;
}

/// The finder's summary: converged, termination, message, period, coordinate_names,
/// fixed_point, multipliers, spectral_radius, stable, iterations, simulations,
/// residual_norm, jacobian, smooth, return_map_jacobian (rows), and for smooth orbits
/// floquet_multipliers and trivial_multiplier. A value not computed (negative) is null.
inline void to_json(nlohmann::ordered_json& j, const LimitCycleSummary& s) {
  const auto known = [](double value) {
    return value >= 0.0 ? nlohmann::ordered_json(value) : nlohmann::ordered_json();
  };
  j = nlohmann::ordered_json::object();
  j["converged"] = s.converged;
  j["termination"] = to_string(s.termination_type);
  j["message"] = s.message;
  j["period"] = known(s.period_sec);
  j["coordinate_names"] = s.coordinate_names;
  j["fixed_point"] = VectorToJson(s.fixed_point);
  j["multipliers"] = MultipliersToJson(s.multipliers);
  j["spectral_radius"] = known(s.spectral_radius);
  j["stable"] = s.is_stable();
  j["iterations"] = s.num_iterations;
  j["simulations"] = s.num_simulations;
  j["residual_norm"] = known(s.residual_norm);
  j["jacobian"] = to_string(s.jacobian_method);
  j["smooth"] = s.is_smooth;
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index r = 0; r < s.return_map_jacobian.rows(); ++r)
    rows.push_back(VectorToJson(s.return_map_jacobian.row(r).transpose()));
  j["return_map_jacobian"] = std::move(rows);
  if (s.monodromy_matrix.size() > 0) {
    j["floquet_multipliers"] = MultipliersToJson(s.floquet_multipliers);
    j["trivial_multiplier"] = MultiplierToJson(s.trivial_multiplier);
  }
}

/// A sweep: {"mode", "axes", "threads", "wall_time_sec", "stopped", "points": [...]}, the
/// computed points only. A kLimitCycle point is its summary with its "values"; a
/// kSimulation point has "values", "succeeded", "end_time", "final_state", "message".
inline void to_json(nlohmann::ordered_json& j, const ParameterSweepResult& result) {
  j = nlohmann::ordered_json::object();
  j["mode"] = result.mode == SweepMode::kLimitCycle ? "limit-cycle" : "simulation";
  j["axes"] = result.axis_names;
  j["threads"] = result.num_threads;
  j["wall_time_sec"] = result.wall_time_sec;
  j["stopped"] = result.stopped;
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const SweepPoint& p : result.points) {
    if (!p.computed) continue;
    nlohmann::ordered_json item = result.mode == SweepMode::kLimitCycle
                                      ? nlohmann::ordered_json(p.summary)
                                      : nlohmann::ordered_json::object();
    item["values"] = p.values;
    if (result.mode == SweepMode::kSimulation) {
      item["succeeded"] = p.succeeded;
      item["end_time"] = p.end_time_sec >= 0.0 ? nlohmann::ordered_json(p.end_time_sec)
                                               : nlohmann::ordered_json();
      item["final_state"] = VectorToJson(p.final_state);
      item["message"] = p.message;
    }
    points.push_back(std::move(item));
  }
  j["points"] = std::move(points);
}

/// A basin sampling: {"coordinate_names", "counts", "none", "no_return", "threads",
/// "wall_time_sec", "stopped", "samples": [{"start", "end", "cycle", "crossings", "time",
/// "message"}]}, the computed samples only.
inline void to_json(nlohmann::ordered_json& j, const BasinResult& result) {
  j = nlohmann::ordered_json::object();
  j["coordinate_names"] = result.coordinate_names;
  j["counts"] = result.counts;
  j["none"] = result.num_none;
  j["no_return"] = result.num_no_return;
  j["threads"] = result.num_threads;
  j["wall_time_sec"] = result.wall_time_sec;
  j["stopped"] = result.stopped;
  nlohmann::ordered_json samples = nlohmann::ordered_json::array();
  for (const BasinSample& s : result.samples) {
    if (!s.computed) continue;
    samples.push_back({{"start", VectorToJson(s.start)},
                       {"end", VectorToJson(s.end)},
                       {"cycle", s.cycle},
                       {"crossings", s.crossings},
                       {"time", s.time_sec},
                       {"message", s.message}});
  }
  j["samples"] = std::move(samples);
}

}  // namespace poincare
