#include "poincare/diagrams/coupled_hoppers.h"

#include <cmath>
#include <limits>
#include <string>

#include "poincare/framework/diagram_builder.h"
#include "poincare/framework/error.h"

namespace poincare::diagrams {

using models::VerticalHopper;

namespace {
void CheckIndex(int i, const char* function) {
  POINCARE_THROW_UNLESS(i == 1 || i == 2, function, ": the hopper index must be 1 or 2; it is ",
                        i, ".");
}
}  // namespace

CoupledHoppers::CoupledHoppers() : CoupledHoppers(Params{}) {}

CoupledHoppers::CoupledHoppers(const Params& params) : params_(params) {
  POINCARE_THROW_UNLESS(params.k_b < 0.0 && params.k_b + std::abs(params.k_s) < 1.0 &&
                            std::isfinite(params.k_s),
                        "CoupledHoppers::CoupledHoppers(): need k_b < 0 and k_b + |k_s| < 1 "
                        "(every set-point k_b - k_s sin(2 pi phi) must be < 1); k_b = ",
                        FormatNumber(params.k_b), ", k_s = ", FormatNumber(params.k_s), ".");
  DiagramBuilder builder;
  const bool model = params.period_source == PhaseEstimator::PeriodSource::kModel;
  for (int i = 0; i < 2; ++i) {
    auto hopper = std::make_unique<VerticalHopper>(params.hopper);
    hopper->set_default_state(params.initial_states[i]);
    hoppers_[i] = builder.AddNamedSystem("hopper" + std::to_string(i + 1), std::move(hopper));
  }
  for (int i = 0; i < 2; ++i) {
    const VerticalHopper::CycleRecord cycle =
        VerticalHopper::ReconstructCycle(params.hopper, params.initial_states[i], 0.0);
    estimators_[i] = builder.AddNamedSystem(
        "phase" + std::to_string(i + 1),
        std::make_unique<PhaseEstimator>(
            PhaseEstimator::Params{.direction = CrossingDirection::kRising,
                                   .period_source = params.period_source,
                                   .initial_period_sec = cycle.period_sec,
                                   .initial_crossing_time_sec = cycle.bottom_time_sec}));
  }
  coupler_ = builder.AddNamedSystem(
      "coupler", std::make_unique<ReferenceFieldCoupler>(
                     ReferenceFieldCoupler::ForHoppers(params.k_b, params.k_s)));
  for (int i = 0; i < 2; ++i) {
    builder.Connect(hoppers_[i]->section_output_port(), estimators_[i]->section_input_port());
    if (model)
      builder.Connect(hoppers_[i]->period_output_port(), estimators_[i]->model_period_input_port());
    builder.Connect(estimators_[i]->phase_output_port(), coupler_->phase_input_port(i + 1));
    builder.Connect(coupler_->command_output_port(i + 1), hoppers_[i]->set_point_input_port());
  }
  diagram_ = builder.Build("coupled_hoppers");
}

CoupledHoppers::~CoupledHoppers() = default;

const VerticalHopper& CoupledHoppers::get_hopper(int i) const {
  CheckIndex(i, "CoupledHoppers::get_hopper()");
  return *hoppers_[i - 1];
}

const PhaseEstimator& CoupledHoppers::get_estimator(int i) const {
  CheckIndex(i, "CoupledHoppers::get_estimator()");
  return *estimators_[i - 1];
}

void CoupledHoppers::SetInitialStates(Context* root, const InitialState& hopper1,
                                      const InitialState& hopper2) const {
  const InitialState* states[2] = {&hopper1, &hopper2};
  for (int i = 0; i < 2; ++i) {
    hoppers_[i]->SetState(root, *states[i]);
    const VerticalHopper::CycleRecord cycle = hoppers_[i]->GetCycle(*root);
    estimators_[i]->SetLastCrossing(root, cycle.bottom_time_sec, cycle.period_sec);
  }
}

double CoupledHoppers::GetPhase(const Context& root, int i) const {
  CheckIndex(i, "CoupledHoppers::GetPhase()");
  const System& estimator = *estimators_[i - 1];
  return estimators_[i - 1]->phase_output_port().Eval(diagram_->GetSubsystemContext(estimator, root))[0];
}

std::vector<CoupledHoppers::Hop> CoupledHoppers::SimulateHops(Simulator* simulator,
                                                              int num_hops) const {
  POINCARE_THROW_UNLESS(simulator != nullptr && &simulator->get_system() == diagram_.get(),
                        "CoupledHoppers::SimulateHops(): the simulator must simulate this "
                        "diagram ('", diagram_->GetPathName(), "').");
  std::vector<Hop> hops;
  hops.reserve(num_hops);
  double previous = std::numeric_limits<double>::quiet_NaN();
  for (int n = 0; n < num_hops; ++n) {
    simulator->StopAtGuard("hopper1/bottom", 1);
    const double t0 = simulator->get_context().get_time();
    // A cycle is a few seconds; this horizon is only a safety net.
    const SimulatorStatus status = simulator->AdvanceTo(t0 + 1e4);
    POINCARE_THROW_UNLESS(status.reason() == SimulatorStatus::Reason::kReachedGuard,
                          "CoupledHoppers::SimulateHops(): hop ", n, " of ", num_hops,
                          " did not reach 'hopper1/bottom': ", status.FormatMessage());
    const Context& root = simulator->get_context();
    const VerticalHopper::CycleRecord c1 = hoppers_[0]->GetCycle(root);
    const VerticalHopper::CycleRecord c2 = hoppers_[1]->GetCycle(root);
    Hop hop;
    hop.time_sec = status.time_sec();
    hop.phase_difference = GetPhase(root, 2);
    hop.bottom_height_1 = c1.bottom_height;
    hop.bottom_height_2 = c2.bottom_height;
    hop.period_1 = hop.time_sec - previous;
    hop.set_point_1 = c1.set_point;
    previous = hop.time_sec;
    hops.push_back(hop);
  }
  simulator->ClearStopConditions();
  return hops;
}

int CoupledHoppers::CountHopsToPhaseTolerance(const std::vector<Hop>& hops, double tolerance) {
  int n = static_cast<int>(hops.size());
  while (n > 0 && std::abs(hops[n - 1].phase_difference - 0.5) < tolerance) --n;
  return n == static_cast<int>(hops.size()) ? -1 : n;
}

}  // namespace poincare::diagrams
