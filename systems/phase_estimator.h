#pragma once
/// @file
/// PhaseEstimator: the phase phi = t^- / s of eq. (3) of Klavins & Koditschek from the
/// crossings of a Poincare section, and the phase velocity 1 / s.
///
/// Units: SI. Times and periods in s; the phase is in cycles, in [0, 1); the phase
/// velocity in cycles/s.

#include <string>

#include <Eigen/Core>

#include "poincare/framework/guard.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {

/// Estimates the phase of a cyclic plant from the crossings of a section. The plant
/// supplies the section as a scalar signal sigma whose zero crossings in the configured
/// direction are the crossings (for the hopper: its `section` output, x' in compression,
/// rising through 0 at each bottom). With t^- = t - t_c the time since the last crossing
/// t_c and s the period of the current cycle,
///
///     phi = t^- / s   (eq. 3),   phi' = 1 / s,
///
/// where s is either
///  - kModel: supplied by a model of the plant on the `model_period` input, evaluated now
///    (for the hopper: the closed-form period s_k(x_b) of the cycle that started at the
///    bottom just passed, with the set-point sampled there; it is constant over a cycle);
///  - kMeasured: the duration of the last completed cycle (between the last two crossings),
///    or initial_period_sec until the first crossing.
/// phi is clamped to [0, 1 - 2^-53]: with a model period it reaches 1 only at the crossing
/// (up to the event time tolerance); with a measured period a cycle longer than the last
/// holds phi just below 1 until the crossing comes.
///
/// @system
/// name: PhaseEstimator
/// input_ports:
/// - section
/// - model_period (kModel only)
/// output_ports:
/// - phase
/// @endsystem
///
/// - Ports: `section` (1), the section signal sigma, read only by the guard; `model_period`
///   (1) [s], declared only for kModel; `phase` (2) = (phi [-], phi' [1/s]), which depends
///   on time, the discrete state and directly on `model_period` (not on `section`).
/// - State: discrete group 0 = (last_crossing_time t_c [s], measured_period [s],
///   num_crossings). For a plant that starts mid-cycle, set t_c to the time of the
///   crossing the plant came from (it may be negative); VerticalHopper::ReconstructCycle()
///   gives it for a hopper.
/// - Parameters: none.
/// - Guards: `section`, sigma crossing 0 in `direction` (an input guard,
///   LeafSystem::DeclareInputGuard(): fed by a guard's output port, such as the hopper's
///   `section`, it is evaluated with that guard, once); reset: measured_period <- t - t_c,
///   t_c <- t, num_crossings += 1.
class PhaseEstimator final : public LeafSystem {
 public:
  enum class PeriodSource {
    kModel,     ///< s from the `model_period` input.
    kMeasured,  ///< s = the duration of the last completed cycle.
  };

  struct Params {
    CrossingDirection direction = CrossingDirection::kRising;
    PeriodSource period_source = PeriodSource::kModel;
    /// kMeasured: the period [s] assumed until the first crossing, > 0.
    double initial_period_sec = 1.0;
    /// The time [s] of the last crossing before the start (may be negative).
    double initial_crossing_time_sec = 0.0;
  };

  /// @throws std::exception if initial_period_sec is not finite and > 0.
  explicit PhaseEstimator(const Params& params);
  /// With the default Params.
  PhaseEstimator();

  PeriodSource period_source() const { return params_.period_source; }
  const InputPort& section_input_port() const { return get_input_port(0); }
  /// @throws std::exception for kMeasured, which has no such port.
  const InputPort& model_period_input_port() const;
  const OutputPort& phase_output_port() const { return get_output_port(0); }

  /// Changes the defaults of the discrete state (before contexts are made from them).
  void set_default_last_crossing(double crossing_time_sec, double measured_period_sec);
  /// Sets the last crossing time and the measured period in `context` (this system's or a
  /// diagram's containing it); the crossing count is kept.
  void SetLastCrossing(Context* context, double crossing_time_sec,
                       double measured_period_sec) const;
  /// (t_c, measured period, count) in `context`.
  Eigen::Vector3d GetCrossingState(const Context& context) const;

  /// The phase computation itself: (phi, phi') for time since crossing `t_minus_sec` and
  /// period `period_sec`. @throws std::exception if period_sec is not finite and > 0.
  static Eigen::Vector2d CalcPhase(double t_minus_sec, double period_sec);

 private:
  Params params_;
};

}  // namespace poincare
