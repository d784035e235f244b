#include "poincare/systems/integrator_system.h"

#include <string>
#include <vector>

#include "poincare/framework/error.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/systems/context_lookup.h"

namespace poincare {

namespace {
Eigen::VectorXd ZeroStateOfSize(int size) {
  POINCARE_THROW_UNLESS(size >= 1, "IntegratorSystem::IntegratorSystem(): the size is ", size,
                        "; expected at least 1.");
  return Eigen::VectorXd::Zero(size);
}
}  // namespace

IntegratorSystem::IntegratorSystem(int size) : IntegratorSystem(ZeroStateOfSize(size)) {}

IntegratorSystem::IntegratorSystem(const Eigen::VectorXd& initial_value) {
  POINCARE_THROW_UNLESS(initial_value.size() >= 1, "IntegratorSystem::IntegratorSystem(): the "
                        "size is 0; expected at least 1.");
  const int n = static_cast<int>(initial_value.size());
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back(internal::StrCat("x", i));
  DeclareContinuousState(initial_value, std::move(names));
  DeclareVectorInputPort("u", n);
  DeclareStateOutputPort("y");
  DeclareDerivativeKernel(
      [](const LeafSystem& system, const LeafContext&, const double* const* inputs, double* xdot) {
        for (int i = 0; i < system.num_continuous_states(); ++i) xdot[i] = inputs[0][i];
      });
}

void IntegratorSystem::set_default_integral_value(const Eigen::VectorXd& value) {
  POINCARE_THROW_UNLESS(value.size() == num_continuous_states(),
                        "IntegratorSystem::set_default_integral_value(): system '",
                        GetPathName(), "' has ", num_continuous_states(),
                        " states but the value has size ", value.size(), ".");
  set_default_continuous_state(value);
}

void IntegratorSystem::SetIntegralValue(Context* context, const Eigen::VectorXd& value) const {
  LeafContext& leaf =
      internal::FindMutableLeafContext(*this, context, "IntegratorSystem::SetIntegralValue()");
  POINCARE_THROW_UNLESS(value.size() == num_continuous_states(),
                        "IntegratorSystem::SetIntegralValue(): system '", GetPathName(),
                        "' has ", num_continuous_states(), " states but the value has size ",
                        value.size(), ".");
  leaf.SetContinuousState(value);
}

}  // namespace poincare
