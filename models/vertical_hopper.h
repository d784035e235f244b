#pragma once
/// @file
/// VerticalHopper: the three-mode vertical hopping leg of Klavins & Koditschek, "Stability
/// of coupled hybrid oscillators", eq. (11), with the thrust law of section 3.1.
///
/// Units: SI. The leg coordinate x is in m (x > 0 in flight, x < 0 while the leg spring is
/// compressed), x' in m/s, time in s, omega in rad/s, gravity in m/s^2; beta and the thrust
/// factor tau are dimensionless; the set-point k_b is a bottom position in m. The mass is
/// 1 kg, so stiffness and damping are per unit mass. The thrust law contains a reference
/// length of 1 m (the "1" in 1 - x_b).

#include <string>

#include <Eigen/Core>

#include "poincare/systems/hybrid_system.h"

namespace poincare::models {

/// A vertical hopping leg, eq. (11) of the seed, with m = 1:
///
///     flight        (x > 0):            x'' = -gravity
///     compression   (x < 0, x' < 0):    x'' = -omega^2 (1 + beta^2) x - 2 omega beta x'
///     decompression (x < 0, x' > 0):    x'' = -omega_2^2 (1 + beta^2) x - 2 omega_2 beta x'
///
/// with beta_2 = beta and omega_2 = omega tau, where the thrust factor
/// tau = (1 - k_b) e^(beta pi) / (1 - x_b) is fixed at each bottom (x_b, 0) from the
/// set-point k_b read there from the `set_point` input. Its bottom-to-bottom map is then
/// f(x_b) = (1 - k_b) x_b / (1 - x_b) (eq. 13), with the stable fixed point k_b.
///
/// @system
/// name: VerticalHopper
/// input_ports:
/// - set_point
/// output_ports:
/// - mode
/// - state
/// - cycle
/// - period
/// - section
/// @endsystem
///
/// - Ports:
///   - `set_point` (1) [m]: k_b, read only by the `bottom` reset (no output depends on it,
///     so it may be fed from the hopper's own phase without an algebraic loop).
///   - `mode` (1): the mode index (kFlight = 0, kCompression = 1, kDecompression = 2).
///   - `state` (2): (x [m], x' [m/s]).
///   - `cycle` (4): the record of the cycle in progress, set at its bottom:
///     (bottom_height x_b [m], bottom_time t_b [s], thrust_factor tau [-],
///     set_point k [m], the k read at that bottom).
///   - `period` (1) [s]: s_k(x_b) = t_d + t_f + t_c, the closed-form duration of the cycle in
///     progress (bottom to next bottom), from the cycle record and the parameters.
///   - `section` (1) [m/s]: the bottom guard's value (LeafSystem::DeclareGuardOutputPort()),
///     x' in compression and -1 in the other modes; its rising zero crossings are the
///     bottoms (the section Sigma = {x < 0, x' = 0} of section 3.1). For a PhaseEstimator,
///     whose guard on it the Simulator evaluates with the bottom guard, once.
///   No output depends directly on the input.
/// - State: continuous (x, x'); discrete group 0 the mode (HybridSystem); discrete group 1
///   the cycle record (x_b, t_b, tau, k) as on the `cycle` port. A state that did not start
///   at a bottom gets the record of the bottom it would have come from (below).
/// - Parameters (numeric, for sweeps): `omega` [rad/s], `beta` [-], `gravity` [m/s^2].
/// - Guards (transitions):
///   - `touchdown` flight -> compression, x falling through 0; no state change.
///   - `bottom` compression -> decompression, x' rising through 0 (the lowest point);
///     reads k_b from `set_point`, records (x_b = x, t_b = t, tau, k_b).
///     @throws std::exception (out of Simulator::AdvanceTo(), which does not catch
///     exceptions from resets) if k_b >= 1 or is not finite (omega_2 = omega tau would be
///     <= 0), or if x_b >= 0 (from x_b = 0 decompression never ends).
///   - `liftoff` decompression -> flight, x rising through 0; no state change.
class VerticalHopper final : public HybridSystem {
 public:
  static constexpr int kFlight = 0;
  static constexpr int kCompression = 1;
  static constexpr int kDecompression = 2;

  /// Model parameters; the defaults are the seed's Figures 2 and 3.
  struct Params {
    double omega = 6.0;     ///< Compression spring frequency parameter [rad/s], > 0.
    double beta = 0.1;      ///< Damping parameter of both spring modes [-], >= 0.
    double gravity = 9.81;  ///< Gravitational acceleration [m/s^2], > 0.
  };

  /// A state of the leg and the set-point of the cycle it is in.
  struct InitialState {
    double height = 1.0;     ///< x [m].
    double velocity = 0.0;   ///< x' [m/s].
    double set_point = -1.5; ///< k [m], < 1: the set-point in force in the cycle in progress.
  };

  /// The cycle in progress, as recorded at (or reconstructed back to) its bottom.
  struct CycleRecord {
    int mode = kFlight;
    double bottom_height = 0.0;   ///< x_b [m].
    double bottom_time_sec = 0.0; ///< t_b [s].
    double thrust_factor = 0.0;   ///< tau [-].
    double set_point = 0.0;       ///< k [m].
    double period_sec = 0.0;      ///< s_k(x_b) [s].
  };

  /// @throws std::exception if a parameter is out of range.
  explicit VerticalHopper(const Params& params);
  /// With the default Params (the seed's omega = 6, beta = 0.1, gravity = 9.81).
  VerticalHopper();

  const InputPort& set_point_input_port() const { return get_input_port(set_point_port_); }
  const OutputPort& state_output_port() const { return get_output_port(state_port_); }
  const OutputPort& cycle_output_port() const { return get_output_port(cycle_port_); }
  const OutputPort& period_output_port() const { return get_output_port(period_port_); }
  const OutputPort& section_output_port() const { return get_output_port(section_port_); }
  /// The discrete-state group holding (x_b, t_b, tau, k).
  int cycle_state_group() const { return 1; }
  const Params& get_default_params() const { return params_; }

  /// The default initial state (see SetState() for how the mode and the cycle record follow
  /// from it). @throws std::exception as SetState().
  void set_default_state(const InitialState& state);

  /// Sets the state of this hopper in `context` (its own or a diagram's containing it) at
  /// the context's time t: x, x' and the mode they imply, and the cycle record of the bottom
  /// this state comes from, found by flowing backwards (the t^- of eq. 2) with set-point
  /// `state.set_point` and the context's parameters:
  ///  - x > 0, or x = 0 with x' > 0: flight;
  ///  - x < 0 with x' < 0, or x = 0 with x' < 0: compression;
  ///  - x < 0 with x' = 0: at a bottom, decompression starts here (t_b = t).
  /// @throws std::exception for a decompression state (x < 0, x' > 0; start from its bottom
  ///         instead), for x = x' = 0, if set_point >= 1, or if no bottom with this set-point
  ///         leads to the state (its lift-off speed would be too large).
  void SetState(Context* context, const InitialState& state) const;

  /// The cycle record that SetState() would write, for parameters `params` at time
  /// `time_sec`. Pure; O(1). @throws std::exception as SetState().
  static CycleRecord ReconstructCycle(const Params& params, const InitialState& state,
                                      double time_sec);

  /// The closed-form period s_k(x_b) = t_d + t_f + t_c [s] of the cycle from the bottom x_b
  /// with set-point k (the corrected eq. 14; see docs/hybrid_events.md).
  static double CalcPeriod(const Params& params, double set_point, double bottom_height);

  /// The cycle record in `context` (its own or a diagram's containing it).
  CycleRecord GetCycle(const Context& context) const;
  /// The parameters in `context`.
  Params GetParams(const Context& context) const;

 private:
  void AdjustDefaultContext(LeafContext* context) const final;
  void WriteState(LeafContext* context, const InitialState& state) const;
  Params ReadParams(const LeafContext& context) const;
  void ApplyBottomReset(LeafContext* context) const;
  // The modes' flows (HybridSystem::ModeFlowFunction; `system` is this hopper).
  static void CalcFlightFlow(const HybridSystem& system, const LeafContext& context,
                             DerivativeOutput* xdot);
  static void CalcCompressionFlow(const HybridSystem& system, const LeafContext& context,
                                  DerivativeOutput* xdot);
  static void CalcDecompressionFlow(const HybridSystem& system, const LeafContext& context,
                                    DerivativeOutput* xdot);

  Params params_;
  InitialState default_state_{};
  int omega_param_ = -1, beta_param_ = -1, gravity_param_ = -1;
  int set_point_port_ = -1, state_port_ = -1, cycle_port_ = -1, period_port_ = -1,
      section_port_ = -1;
};

}  // namespace poincare::models
