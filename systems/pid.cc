#include "poincare/systems/pid.h"

#include <cmath>
#include <string>
#include <vector>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"

namespace poincare {

namespace {
Eigen::VectorXd Broadcast(int size, double gain) {
  POINCARE_THROW_UNLESS(size >= 1, "Pid::Pid(): the size is ", size, "; expected at least 1.");
  return Eigen::VectorXd::Constant(size, gain);
}

void CheckGain(const char* name, const Eigen::VectorXd& gain) {
  for (Eigen::Index i = 0; i < gain.size(); ++i)
    POINCARE_THROW_UNLESS(std::isfinite(gain[i]), "Pid::Pid(): ", name, "[", i, "] is ",
                          gain[i], "; expected a finite gain.");
}
}  // namespace

Pid::Pid(double kp, double ki, double kd, int size)
    : Pid(Broadcast(size, kp), Broadcast(size, ki), Broadcast(size, kd)) {}

Pid::Pid(const Eigen::VectorXd& kp, const Eigen::VectorXd& ki, const Eigen::VectorXd& kd) {
  POINCARE_THROW_UNLESS(kp.size() >= 1 && kp.size() == ki.size() && kp.size() == kd.size(),
                        "Pid::Pid(): the gains have sizes ", kp.size(), " (kp), ", ki.size(),
                        " (ki) and ", kd.size(),
                        " (kd); expected one size of at least 1 (one gain per channel).");
  CheckGain("kp", kp);
  CheckGain("ki", ki);
  CheckGain("kd", kd);
  const int n = static_cast<int>(kp.size());
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(internal::StrCat("integral", i));
  DeclareContinuousState(Eigen::VectorXd::Zero(n), std::move(names));
  DeclareNumericParameter("kp", kp);
  DeclareNumericParameter("ki", ki);
  DeclareNumericParameter("kd", kd);
  DeclareVectorInputPort("error", n);
  DeclareVectorInputPort("error_rate", n);
  DeclareVectorOutputPort(
      "control", n,
      [this](const LeafContext& context, Eigen::VectorXd* control) {
        const Eigen::VectorXd& e = get_input_port(0).Eval(context);
        const Eigen::VectorXd& e_rate = get_input_port(1).Eval(context);
        *control = context.get_numeric_parameter(0).cwiseProduct(e) +
                   context.get_numeric_parameter(1).cwiseProduct(context.get_continuous_state()) +
                   context.get_numeric_parameter(2).cwiseProduct(e_rate);
      },
      Prerequisites::Of({Source::kContinuousState, Source::kParameters}).AndInput(0).AndInput(1));
}

void Pid::DoCalcTimeDerivatives(const LeafContext& context, DerivativeOutput* derivatives) const {
  *derivatives = get_input_port(0).Eval(context);
}

}  // namespace poincare
