#include "poincare/systems/phase_estimator.h"

#include <algorithm>
#include <cmath>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/systems/context_lookup.h"

namespace poincare {

PhaseEstimator::PhaseEstimator() : PhaseEstimator(Params{}) {}

PhaseEstimator::PhaseEstimator(const Params& params) : params_(params) {
  POINCARE_THROW_UNLESS(std::isfinite(params.initial_period_sec) && params.initial_period_sec > 0,
                        "PhaseEstimator::PhaseEstimator(): initial_period_sec must be finite "
                        "and > 0; it is ", params.initial_period_sec, ".");
  POINCARE_THROW_UNLESS(std::isfinite(params.initial_crossing_time_sec),
                        "PhaseEstimator::PhaseEstimator(): initial_crossing_time_sec must be "
                        "finite; it is ", params.initial_crossing_time_sec, ".");
  DeclareDiscreteState(
      Eigen::Vector3d(params.initial_crossing_time_sec, params.initial_period_sec, 0.0));
  DeclareVectorInputPort("section", 1, {"sigma"});
  const bool model = params.period_source == PeriodSource::kModel;
  Prerequisites prerequisites = Prerequisites::Of({Source::kTime, Source::kDiscreteState});
  if (model) {
    DeclareVectorInputPort("model_period", 1, {"period"});
    prerequisites.AndInput(1);
  }
  DeclareVectorOutputPort(
      "phase", 2,
      [this, model](const LeafContext& c, Eigen::VectorXd* y) {
        const Eigen::VectorXd& d = c.get_discrete_state(0);
        const double s = model ? get_input_port(1).Eval(c)[0] : d[1];
        POINCARE_THROW_UNLESS(std::isfinite(s) && s > 0.0, "PhaseEstimator: output 'phase' of system '",
                              GetPathName(), "' at t = ", FormatNumber(c.get_time()),
                              " s: the period ", s, " s (",
                              model ? "input 'model_period'" : "measured",
                              ") must be finite and > 0.");
        *y = CalcPhase(c.get_time() - d[0], s);
      },
      prerequisites, {"phase", "phase_velocity"});
  DeclareInputGuard(
      "section", params.direction, 0,
      [](LeafContext* c) {
        Eigen::VectorXd& d = c->GetMutableDiscreteState(0);
        const double t = c->get_time();
        d[1] = t - d[0];
        d[0] = t;
        d[2] += 1.0;
      });
}

const InputPort& PhaseEstimator::model_period_input_port() const {
  POINCARE_THROW_UNLESS(params_.period_source == PeriodSource::kModel,
                        "PhaseEstimator::model_period_input_port(): system '", GetPathName(),
                        "' measures its period (PeriodSource::kMeasured) and has no input "
                        "'model_period'.");
  return get_input_port(1);
}

Eigen::Vector2d PhaseEstimator::CalcPhase(double t_minus, double s) {
  POINCARE_THROW_UNLESS(std::isfinite(s) && s > 0.0, "PhaseEstimator::CalcPhase(): the period ",
                        s, " s must be finite and > 0.");
  constexpr double kBelowOne = 1.0 - 0x1p-53;
  return {std::clamp(t_minus / s, 0.0, kBelowOne), 1.0 / s};
}

void PhaseEstimator::set_default_last_crossing(double t_c, double measured) {
  set_default_discrete_state(0, Eigen::Vector3d(t_c, measured, default_discrete_state()[0][2]));
}

void PhaseEstimator::SetLastCrossing(Context* context, double t_c, double measured) const {
  LeafContext& c = internal::FindMutableLeafContext(*this, context,
                                                     "PhaseEstimator::SetLastCrossing()");
  const double count = c.get_discrete_state(0)[2];
  c.SetDiscreteState(0, Eigen::Vector3d(t_c, measured, count));
}

Eigen::Vector3d PhaseEstimator::GetCrossingState(const Context& context) const {
  return internal::FindLeafContext(*this, context, "PhaseEstimator::GetCrossingState()")
      .get_discrete_state(0);
}

}  // namespace poincare
