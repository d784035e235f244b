#pragma once
/// @file
/// A walk of the SemiQuad walker (diagrams/semiquad_walker.h) and its report, the engine of
/// `poincare simulate semiquad-walker` and of the walker's tests: the nominal phases that
/// the PID against references in time follows (from the reduced dynamics), a ready walker, how many steps it took,
/// whether and why it fell, step length, step time and speed, the smallest normal force,
/// the deviation from the nominal gait at each phase-4 to phase-1 switch, and the largest
/// |I| (the integral of motion (2.8) of each phase's reduced dynamics, measured from the
/// nominal start: the thesis's distance to the optimal trajectory, Figure 3.10) along the
/// closed loop; and the step-to-step cycle by the limit-cycle finder.
///
/// A step is a full gait cycle, from one phase-4 to phase-1 switch (the back foot lands)
/// to the next: both feet move forward once.
///
/// Units: SI (m, s, rad, rad/s, N).

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "poincare/analysis/limit_cycle_finder.h"
#include "poincare/diagrams/semiquad_walker.h"
#include "poincare/framework/simulator.h"
#include "poincare/systems/multibody/multibody_model.h"

namespace poincare {

/// The nominal phases of the Appendix B gait on `model` (phases 1..4 in this order): phase
/// 3 from rest at `phase3_start_theta` (0.35 of (B.7); the dynamic double support ends at
/// 0.352748, SemiQuadWalkerPlant::phase3_start_theta()) to rest, phase 4 from there to the
/// foot contact (3.4), phase 1 from rest at 2.7900 (B.1) to rest, phase 2 from there to the
/// foot contact; the readings of docs/semiquad_gait.md. Sampled every `sample_period_sec` [s].
/// @throws std::exception if a phase does not end as designed within 5 s.
std::vector<diagrams::SemiQuadNominalPhase> MakeSemiQuadNominalPhases(
    const MultibodyModel& model, double sample_period_sec = 1e-3,
    double phase3_start_theta = 0.35);

/// Fills options->nominal_phases (MakeSemiQuadNominalPhases() on options->model, phase 3
/// from the plant's phase3_start_theta()) if empty.

void AddSemiQuadNominalPhases(diagrams::SemiQuadWalkerOptions* options);

/// diagrams::MakeSemiQuadWalkerOptions(law, motors) with the nominal phases: ready for any
/// law.
diagrams::SemiQuadWalkerOptions MakeSemiQuadWalkerOptionsWithNominalPhases(
    VirtualConstraintControlLaw law, bool motors = false);

/// A walker for `law` (with its gains) and `motors`, with the nominal phases.
std::unique_ptr<diagrams::SemiQuadWalker> MakeSemiQuadWalker(VirtualConstraintControlLaw law,
                                                             bool motors = false);

/// What SimulateSemiQuadWalk() runs.
struct SemiQuadWalkOptions {
  /// The diagram (controller, motors, double support). Default: the thesis's PID on the
  /// joints against references in time (Appendix A.3), no motors. Empty nominal phases
  /// are filled in (AddSemiQuadNominalPhases()).
  diagrams::SemiQuadWalkerOptions walker =
      diagrams::MakeSemiQuadWalkerOptions(VirtualConstraintControlLaw::kPidOnTimeReference);
  /// Steps (phase-4 to phase-1 switches) to walk, >= 1.
  int steps = 20;
  /// A phase that lasts longer than this [s] counts as a fall (the robot is stuck).
  double max_phase_duration_sec = 3.0;
  /// theta must stay within each phase's nominal range widened by this [rad].
  double theta_margin_rad = 0.3;
  /// The simulator's tolerances (1e-8 by default: the deviations it reports are ~1e-6).
  SimulatorOptions simulator{.integrator = {.relative_tolerance = 1e-8,
                                            .absolute_tolerance = 1e-8}};
  /// Compute the max |I| per phase (one quadrature pass per phase and step).
  bool compute_integral_of_motion = true;
  /// Keep the trajectory (every integration step and event) for WriteCsv().
  bool record_trajectory = false;
};

/// One step's phase-4 to phase-1 switch.
struct SemiQuadStepRecord {
  int step = 0;                 ///< 1, 2, ...
  double time_sec{};            ///< when the back foot landed [s]
  double theta{};               ///< theta- at the switch [rad]
  double theta_dot{};           ///< theta'- [rad/s]
  double theta_deviation{};     ///< theta- minus the nominal phase-4 end (0.838108) [rad]
  double theta_dot_deviation{}; ///< theta'- minus the nominal (2.51429) [rad/s]
};

/// The result of SimulateSemiQuadWalk().
struct SemiQuadWalkReport {
  std::string controller;  ///< "computed-torque", "pid", "pid-on-y"
  bool motors = false;
  std::string double_support;  ///< "kinematic" or "dynamic"
  int steps_requested = 0;
  int steps_completed = 0;
  /// The walk ended early: a normal force <= 0, theta outside its phase's range, a phase
  /// that did not end, a Zeno run or a simulator failure (fall_reason says which).
  bool fell = false;
  bool zeno = false;
  std::string fall_reason;
  /// One line: the simulator's message, or the fall with its time.
  std::string message = "SimulateSemiQuadWalk() was not called.";
  double final_time_sec{};
  /// The step measures, from the landings: NaN (JSON null) when fewer than two steps were
  /// completed, with `step_measures_unavailable` saying so.
  double step_length_m = kNotMeasured;  ///< mean forward motion of the stance foot per step [m]
  double step_time_sec = kNotMeasured;  ///< mean time between phase-4 to phase-1 switches [s]
  double speed_m_per_s = kNotMeasured;  ///< step_length_m / step_time_sec
  /// Empty when the step measures were computed, else why not (one line).
  std::string step_measures_unavailable;
  double min_normal_force_N{};     ///< the stance (front) foot's, over all modes [N]
  std::array<double, 5> min_normal_force_by_mode_N{};  ///< phases 1-4, double support (front foot)
  /// The rear foot's in the dynamic double support [N] (+inf where not modelled); negative
  /// is a pull (SemiQuadRearContact::kBilateral).
  double min_rear_normal_force_N{};
  std::array<double, 4> max_abs_integral{};            ///< per phase [rad^2/s^2]
  std::vector<SemiQuadStepRecord> steps;
  /// max |deviation(step k)| / max |deviation(step 1)| over (theta, theta'); <= 1 when the
  /// deviation does not grow; NaN (JSON null) when no step was completed.
  double deviation_growth = kNotMeasured;
  static constexpr double kNotMeasured = std::numeric_limits<double>::quiet_NaN();

  /// The recorded trajectory (record_trajectory): per sample the time, mode, q (5), v (5),
  /// the reference of q2..q5 and its rate (8; in double support the path of q1..q3 and NaN),
  /// the stance and rear ground reactions (f_x, f_z each), and the current phase's nominal
  /// (theta*, theta*') at the time since the phase began (NaN in double support).
  std::vector<double> time_sec;
  std::vector<Eigen::VectorXd> samples;
  static std::vector<std::string> CsvColumns();

  /// @throws std::exception if nothing was recorded or the file cannot be written.
  void WriteCsv(const std::string& path) const;
};

/// "computed-torque", "pid" (kPidOnTimeReference) or "pid-on-y" (kPid).
const char* SemiQuadControllerName(VirtualConstraintControlLaw law);

/// Walks options.steps steps from the phase-3 start at rest (B.7) and reports. Expected
/// failures (a fall) are in the report, not thrown. Cost: about one second of CPU per
/// 3-4 steps at the default tolerances.
/// @throws std::exception if the options are invalid (steps < 1, a duration <= 0).
SemiQuadWalkReport SimulateSemiQuadWalk(const SemiQuadWalkOptions& options = {});

/// The step-to-step cycle: a fixed point of the return map on the phase-4 to phase-1 guard
/// ("semiquad/phase4_to_phase1", after its reset), in the coordinates q1..q5 (v = 0 there
/// with SemiQuadLandingVelocity::kStop; with kCarry v1..v5 too). The controller's integral
/// restarts at each switch and is not a coordinate. Warm-up: one step from the phase-3
/// start. Simulated at 1e-10 with a residual tolerance of 1e-7: under the PID against
/// references in time a step repeats only to ~1e-8 at any integrator tolerance (the .cc
/// says why). With the kinematic double support the map is constant (the state is reset
/// each step): its multipliers are the simulation's noise over the difference step.
/// Cost: 1 + 2 x (number of coordinates) simulations of a step per iteration.
LimitCycleFinderOptions MakeSemiQuadStepToStepFinderOptions(
    const diagrams::SemiQuadWalker& walker);
/// A context of walker.get_diagram() at the phase-3 start at rest (the walks' start).
std::unique_ptr<Context> MakeSemiQuadWalkStartContext(const diagrams::SemiQuadWalker& walker);

}  // namespace poincare
