#pragma once
/// @file
/// The limit-cycle finder's summary as JSON, as the command-line tool and the sweeps write it.
/// Apart from limit_cycle_finder.h so that the finder's header does not bring in the JSON
/// writer.

#include <complex>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/framework/json_writer.h"

namespace poincare {

/// A multiplier as the JSON object {"re": ..., "im": ...} used by every report.
JsonValue MultiplierToJson(const std::complex<double>& multiplier);

/// The summary as a JSON object: converged, termination, message, period, fixed_point,
/// coordinate_names, multipliers, spectral_radius, stable, iterations, simulations,
/// residual_norm, jacobian, smooth, return_map_jacobian (rows), and for smooth orbits
/// floquet_multipliers and trivial_multiplier.
JsonValue LimitCycleSummaryToJson(const LimitCycleSummary& summary);

}  // namespace poincare
