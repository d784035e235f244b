#include "poincare/framework/leaf_system.h"

#include <cmath>
#include <functional>

#include "poincare/framework/leaf_context.h"
#include "poincare/framework/system_names.h"

namespace poincare {

LeafSystem::LeafSystem() = default;
LeafSystem::~LeafSystem() = default;

void LeafSystem::CheckNotFinalized(const char* function) const {
  POINCARE_THROW_UNLESS(!finalized_, "LeafSystem::", function, ": system '", GetPathName(),
                        "' already made a context; declare everything in the constructor.");
}

const std::string& LeafSystem::get_numeric_parameter_name(NumericParameterIndex index) const {
  return param_names_.at(index);
}

NumericParameterIndex LeafSystem::GetNumericParameterIndex(std::string_view name) const {
  for (int i = 0; i < num_numeric_parameters(); ++i)
    if (param_names_[i] == name) return i;
  internal::ThrowLogicError(internal::StrCat(
      "LeafSystem::GetNumericParameterIndex(): system '", GetPathName(),
      "' has no numeric parameter named '", name, "'; its parameters are ",
      QuoteNames(param_names_), "."));
}

const Guard& LeafSystem::GetGuard(std::string_view name) const {
  std::vector<std::string> names;
  for (const auto& guard : guards_) {
    if (guard->get_name() == name) return *guard;
    names.push_back(guard->get_name());
  }
  internal::ThrowLogicError(internal::StrCat("LeafSystem::GetGuard(): system '", GetPathName(),
                                             "' has no guard named '", name, "'; its guards are ",
                                             QuoteNames(names), "."));
}

bool LeafSystem::HasGuard(std::string_view name) const {
  for (const auto& guard : guards_)
    if (guard->get_name() == name) return true;
  return false;
}

InputPort& LeafSystem::DeclareVectorInputPort(std::string name, int size,
                                              std::vector<std::string> element_names) {
  CheckNotFinalized("DeclareVectorInputPort()");
  return AddInputPort(std::move(name), PortDataType::kVector, size, std::move(element_names),
                      nullptr);
}

// The Declare*() functions have checked that the system is not finalized and validated
// their arguments before anything is added, so a failed declaration leaves nothing behind.
CacheEntryIndex LeafSystem::AddCacheEntry(std::unique_ptr<CacheEntryDeclaration> entry) {
  cache_entries_.push_back(std::move(entry));
  return num_cache_entries() - 1;
}

CacheEntryIndex LeafSystem::GetCacheEntryIndex(std::string_view name) const {
  std::vector<std::string> names;
  for (int c = 0; c < num_cache_entries(); ++c) {
    if (cache_entries_[c]->name == name) return c;
    names.push_back(cache_entries_[c]->name);
  }
  internal::ThrowLogicError(internal::StrCat(
      "LeafSystem::GetCacheEntryIndex(): system '", GetPathName(),
      "' has no cache entry named '", name, "'; its entries are ", QuoteNames(names), "."));
}

OutputPort& LeafSystem::DeclareVectorOutputPort(std::string name, int size, VectorCalc calc,
                                                Prerequisites prerequisites,
                                                std::vector<std::string> element_names) {
  CheckNotFinalized("DeclareVectorOutputPort()");
  POINCARE_THROW_UNLESS(static_cast<bool>(calc), "LeafSystem::DeclareVectorOutputPort(): ",
                        "output port '", name, "' of system '", GetPathName(),
                        "' has no calc function.");
  return AddVectorOutputPort(std::move(name), size, std::move(calc), nullptr,
                             std::move(prerequisites), std::move(element_names));
}

OutputPort& LeafSystem::DeclareVectorOutputPort(std::string name, int size, VectorKernel kernel,
                                                Prerequisites prerequisites,
                                                std::vector<std::string> element_names) {
  CheckNotFinalized("DeclareVectorOutputPort()");
  POINCARE_THROW_UNLESS(kernel != nullptr, "LeafSystem::DeclareVectorOutputPort(): ",
                        "output port '", name, "' of system '", GetPathName(),
                        "' has no kernel.");
  return AddVectorOutputPort(std::move(name), size, {}, kernel, std::move(prerequisites),
                             std::move(element_names));
}

OutputPort& LeafSystem::DeclareStateOutputPort(std::string name, int start, int size,
                                               std::vector<std::string> element_names) {
  CheckNotFinalized("DeclareStateOutputPort()");
  const int n = num_continuous_states();
  POINCARE_THROW_UNLESS(n > 0, "LeafSystem::DeclareStateOutputPort(): output port '", name,
                        "' of system '", GetPathName(), "': the system has no continuous "
                        "state yet; declare the continuous state first.");
  if (size < 0) size = n - start;
  POINCARE_THROW_UNLESS(start >= 0 && size >= 0 && start + size <= n,
                        "LeafSystem::DeclareStateOutputPort(): output port '", name,
                        "' of system '", GetPathName(), "' is elements [", start, ", ",
                        start + size, ") of a continuous state of ", n, " elements; declare "
                        "the continuous state first, and a range within it.");
  OutputPort& port = AddVectorOutputPort(
      std::move(name), size,
      [start, size](const LeafContext& context, Eigen::VectorXd* y) {
        *y = context.get_continuous_state().segment(start, size);
      },
      nullptr, Prerequisites::Of({Source::kContinuousState}), std::move(element_names));
  cache_entries_[output_cache_index_.back()]->state_start = start;
  return port;
}

OutputPort& LeafSystem::AddVectorOutputPort(std::string name, int size, VectorCalc calc,
                                            VectorKernel kernel, Prerequisites prerequisites,
                                            std::vector<std::string> element_names) {
  OutputPort& port = AddOutputPort(name, PortDataType::kVector, size, std::move(element_names),
                                   nullptr);
  auto entry = std::make_unique<CacheEntryDeclaration>();
  entry->name = "output " + name;
  entry->prerequisites = std::move(prerequisites);
  entry->data_type = PortDataType::kVector;
  entry->size = size;
  entry->calc_vector = std::move(calc);
  entry->kernel = kernel;
  entry->output_port_index = port.get_index();
  output_cache_index_.push_back(AddCacheEntry(std::move(entry)));
  return port;
}

void LeafSystem::DeclareDerivativeKernel(VectorKernel kernel) {
  CheckNotFinalized("DeclareDerivativeKernel()");
  POINCARE_THROW_UNLESS(kernel != nullptr, "LeafSystem::DeclareDerivativeKernel(): system '",
                        GetPathName(), "': the kernel is null.");
  derivative_kernel_ = kernel;
}

OutputPort& LeafSystem::DeclareAbstractOutputPortErased(
    std::string name, std::unique_ptr<AbstractValue> model,
    std::function<void(const LeafContext&, AbstractValue*)> calc, Prerequisites prereqs) {
  CheckNotFinalized("DeclareAbstractOutputPort()");
  POINCARE_THROW_UNLESS(static_cast<bool>(calc), "LeafSystem::DeclareAbstractOutputPort(): ",
                        "output port '", name, "' of system '", GetPathName(),
                        "' has no calc function.");
  OutputPort& port = AddOutputPort(name, PortDataType::kAbstract, 0, {}, model->Clone());
  auto entry = std::make_unique<CacheEntryDeclaration>();
  entry->name = "output " + name;
  entry->prerequisites = std::move(prereqs);
  entry->data_type = PortDataType::kAbstract;
  entry->model_value = std::move(model);
  entry->calc_abstract = std::move(calc);
  entry->output_port_index = port.get_index();
  output_cache_index_.push_back(AddCacheEntry(std::move(entry)));
  return port;
}

CacheEntryIndex LeafSystem::DeclareVectorCacheEntry(std::string name, int size, VectorCalc calc,
                                        Prerequisites prerequisites) {
  CheckNotFinalized("DeclareVectorCacheEntry()");
  POINCARE_THROW_UNLESS(static_cast<bool>(calc), "LeafSystem::DeclareVectorCacheEntry(): ",
                        "cache entry '", name, "' of system '", GetPathName(),
                        "' has no calc function.");
  POINCARE_THROW_UNLESS(size >= 0, "LeafSystem::DeclareVectorCacheEntry(): cache entry '", name,
                        "' of system '", GetPathName(), "' has negative size ", size, ".");
  auto entry = std::make_unique<CacheEntryDeclaration>();
  entry->name = std::move(name);
  entry->prerequisites = std::move(prerequisites);
  entry->data_type = PortDataType::kVector;
  entry->size = size;
  entry->calc_vector = std::move(calc);
  return AddCacheEntry(std::move(entry));
}

CacheEntryIndex LeafSystem::DeclareAbstractCacheEntryErased(
    std::string name, std::unique_ptr<AbstractValue> model,
    std::function<void(const LeafContext&, AbstractValue*)> calc, Prerequisites prerequisites) {
  CheckNotFinalized("DeclareCacheEntry()");
  POINCARE_THROW_UNLESS(static_cast<bool>(calc), "LeafSystem::DeclareCacheEntry(): cache entry '",
                        name, "' of system '", GetPathName(), "' has no calc function.");
  auto entry = std::make_unique<CacheEntryDeclaration>();
  entry->name = std::move(name);
  entry->prerequisites = std::move(prerequisites);
  entry->data_type = PortDataType::kAbstract;
  entry->model_value = std::move(model);
  entry->calc_abstract = std::move(calc);
  return AddCacheEntry(std::move(entry));
}

const AbstractValue& LeafSystem::EvalCacheAbstract(const LeafContext& context,
                                                   CacheEntryIndex cache_index) const {
  ValidateContext(context, "LeafSystem::EvalCacheEntry()");
  return context.EvalCacheAbstract(cache_index);
}

AbstractValue& LeafSystem::GetMutableScratchValue(const LeafContext& context, int index) const {
  ValidateContext(context, "LeafSystem::GetMutableScratch()");
  POINCARE_THROW_UNLESS(index >= 0 && index < num_scratch_entries(),
                        "LeafSystem::GetMutableScratch(): system '", GetPathName(), "' has ",
                        num_scratch_entries(), " scratch entries; index ", index,
                        " does not exist.");
  return context.GetMutableScratchValue(index);
}

void LeafSystem::DeclareContinuousState(const Eigen::VectorXd& default_value,
                                        std::vector<std::string> names) {
  CheckNotFinalized("DeclareContinuousState()");
  POINCARE_THROW_UNLESS(names.empty() || static_cast<int>(names.size()) == default_value.size(),
                        "LeafSystem::DeclareContinuousState(): system '", GetPathName(), "' has ",
                        default_value.size(), " states but ", names.size(), " names.");
  for (const auto& entry : cache_entries_) {
    POINCARE_THROW_UNLESS(entry->state_start < 0 || default_value.size() == default_xc_.size(),
                          "LeafSystem::DeclareContinuousState(): system '", GetPathName(),
                          "': the state output '", entry->name.substr(7), "' (elements [",
                          entry->state_start, ", ", entry->state_start + entry->size,
                          ")) was declared on a continuous state of ", default_xc_.size(),
                          " elements, and this one has ", default_value.size(),
                          "; declare the continuous state before its state outputs.");
  }
  default_xc_ = default_value;
  xc_names_ = names.empty() ? std::vector<std::string>(default_value.size()) : std::move(names);
}

DiscreteStateIndex LeafSystem::DeclareDiscreteState(const Eigen::VectorXd& default_value) {
  CheckNotFinalized("DeclareDiscreteState()");
  default_xd_.push_back(default_value);
  return num_discrete_state_groups() - 1;
}

NumericParameterIndex LeafSystem::DeclareNumericParameter(std::string name,
                                                          const Eigen::VectorXd& default_value) {
  CheckNotFinalized("DeclareNumericParameter()");
  for (const auto& existing : param_names_)
    POINCARE_THROW_UNLESS(existing != name, "LeafSystem::DeclareNumericParameter(): system '",
                          GetPathName(), "' declares two parameters named '", name, "'.");
  param_names_.push_back(std::move(name));
  default_params_.push_back(default_value);
  return num_numeric_parameters() - 1;
}

const Guard& LeafSystem::DeclareGuard(std::string name, CrossingDirection direction,
                                      Guard::Function function, Guard::Reset reset,
                                      GuardOptions options) {
  CheckNotFinalized("DeclareGuard()");
  POINCARE_THROW_UNLESS(!name.empty(), "LeafSystem::DeclareGuard(): system '", GetPathName(),
                        "' declares a guard with an empty name.");
  POINCARE_THROW_UNLESS(!HasGuard(name), "LeafSystem::DeclareGuard(): system '", GetPathName(),
                        "' declares two guards named '", name, "'; guard names must be unique.");
  POINCARE_THROW_UNLESS(static_cast<bool>(function), "LeafSystem::DeclareGuard(): guard '", name,
                        "' of system '", GetPathName(), "' has no function.");
  POINCARE_THROW_UNLESS(options.max_sampling_interval_sec > 0.0,
                        "LeafSystem::DeclareGuard(): guard '", name, "' of system '",
                        GetPathName(), "': GuardOptions::max_sampling_interval_sec must be > 0 "
                        "(infinity for no bound); it is ", options.max_sampling_interval_sec,
                        ".");
  guards_.push_back(std::unique_ptr<Guard>(new Guard(this, num_guards(), std::move(name),
                                                     direction, std::move(function),
                                                     std::move(reset), std::move(options))));
  return *guards_.back();
}

const Guard& LeafSystem::DeclareInputGuard(std::string name, CrossingDirection direction,
                                           InputPortIndex input_port, Guard::Reset reset,
                                           GuardOptions options) {
  CheckNotFinalized("DeclareInputGuard()");
  POINCARE_THROW_UNLESS(input_port >= 0 && input_port < num_input_ports() &&
                            get_input_port(input_port).get_data_type() == PortDataType::kVector &&
                            get_input_port(input_port).size() == 1,
                        "LeafSystem::DeclareInputGuard(): guard '", name, "' of system '",
                        GetPathName(), "' reads input port ", input_port,
                        ", which must be a vector input of size 1 (the system has ",
                        num_input_ports(), " input ports).");
  const InputPort* port = &get_input_port(input_port);
  const Guard& guard = DeclareGuard(
      std::move(name), direction, [port](const LeafContext& c) { return port->Eval(c)[0]; },
      std::move(reset), std::move(options));
  guards_.back()->value_input_port_ = input_port;
  return guard;
}

OutputPort& LeafSystem::DeclareGuardOutputPort(std::string name, const Guard& guard,
                                               Prerequisites prerequisites,
                                               std::vector<std::string> element_names) {
  CheckNotFinalized("DeclareGuardOutputPort()");
  POINCARE_THROW_UNLESS(&guard.get_system() == this, "LeafSystem::DeclareGuardOutputPort(): "
                        "output port '", name, "' of system '", GetPathName(), "' would carry ",
                        guard.GetDescription(), ", which belongs to another system.");
  const Guard* g = &guard;
  OutputPort& port = DeclareVectorOutputPort(
      std::move(name), 1,
      [g](const LeafContext& c, Eigen::VectorXd* y) {
        (*y)[0] = g->IsActive(c) ? g->EvaluateFunction(c) : g->inactive_value();
      },
      std::move(prerequisites), std::move(element_names));
  port.guard_value_ = g;
  return port;
}

void LeafSystem::DeclarePeriodicDiscreteUpdate(double period_sec, double offset_sec,
                                               decltype(PeriodicDiscreteUpdate::update) update) {
  CheckNotFinalized("DeclarePeriodicDiscreteUpdate()");
  POINCARE_THROW_UNLESS(std::isfinite(period_sec) && period_sec > 0.0,
                        "LeafSystem::DeclarePeriodicDiscreteUpdate(): system '", GetPathName(),
                        "': the period must be positive and finite, but it is ", period_sec,
                        " s.");
  POINCARE_THROW_UNLESS(std::isfinite(offset_sec) && offset_sec >= 0.0,
                        "LeafSystem::DeclarePeriodicDiscreteUpdate(): system '", GetPathName(),
                        "': the offset must be non-negative, but it is ", offset_sec, " s.");
  POINCARE_THROW_UNLESS(static_cast<bool>(update),
                        "LeafSystem::DeclarePeriodicDiscreteUpdate(): system '", GetPathName(),
                        "': the update function is empty.");
  periodic_updates_.push_back({period_sec, offset_sec, std::move(update)});
}

void LeafSystem::DeclarePerStepUpdate(std::function<void(LeafContext*)> update) {
  CheckNotFinalized("DeclarePerStepUpdate()");
  POINCARE_THROW_UNLESS(static_cast<bool>(update), "LeafSystem::DeclarePerStepUpdate(): system '",
                        GetPathName(), "': the update function is empty.");
  per_step_updates_.push_back(std::move(update));
}

void LeafSystem::set_default_continuous_state(const Eigen::VectorXd& value) {
  POINCARE_THROW_UNLESS(value.size() == default_xc_.size(),
                        "LeafSystem::set_default_continuous_state(): system '", GetPathName(),
                        "' has ", default_xc_.size(), " continuous states but the value has ",
                        value.size(), ".");
  default_xc_ = value;
}

void LeafSystem::set_default_discrete_state(DiscreteStateIndex group,
                                            const Eigen::VectorXd& value) {
  POINCARE_THROW_UNLESS(group >= 0 && group < num_discrete_state_groups() &&
                            value.size() == default_xd_[group].size(),
                        "LeafSystem::set_default_discrete_state(): system '", GetPathName(),
                        "': no discrete group ", group, " of size ", value.size(), ".");
  default_xd_[group] = value;
}

void LeafSystem::set_default_numeric_parameter(NumericParameterIndex index,
                                               const Eigen::VectorXd& value) {
  POINCARE_THROW_UNLESS(index >= 0 && index < num_numeric_parameters() &&
                            value.size() == default_params_[index].size(),
                        "LeafSystem::set_default_numeric_parameter(): system '", GetPathName(),
                        "': no parameter ", index, " of size ", value.size(), ".");
  default_params_[index] = value;
}

void LeafSystem::DoCalcTimeDerivatives(const LeafContext& context,
                                       DerivativeOutput* derivatives) const {
  if (derivative_kernel_ != nullptr) {
    internal::KernelInputs inputs(context, nullptr);
    derivative_kernel_(*this, context, inputs.data(), derivatives->data());
    return;
  }
  POINCARE_THROW_UNLESS(derivatives->size() == 0, "LeafSystem: system '", GetPathName(),
                        "' declares ", derivatives->size(),
                        " continuous states but does not override DoCalcTimeDerivatives().");
}

void LeafSystem::AdjustDefaultContext(LeafContext*) const {}

const Eigen::VectorXd& LeafSystem::EvalCacheVector(const LeafContext& context,
                                                   CacheEntryIndex cache_index) const {
  return context.EvalCacheVector(cache_index);
}

std::unique_ptr<Context> LeafSystem::DispatchCreateDefaultContext() const {
  return std::make_unique<LeafContext>(this);
}

void LeafSystem::DispatchSetDefaultContext(Context* context) const {
  auto* leaf = static_cast<LeafContext*>(context);
  leaf->SetContinuousState(default_xc_);
  for (int g = 0; g < num_discrete_state_groups(); ++g) leaf->SetDiscreteState(g, default_xd_[g]);
  for (int i = 0; i < num_abstract_states(); ++i)
    leaf->GetMutableAbstractStateValue(i).SetFrom(*default_xa_[i]);
  for (int i = 0; i < num_numeric_parameters(); ++i)
    leaf->SetNumericParameter(i, default_params_[i]);
  AdjustDefaultContext(leaf);
}

void LeafSystem::DispatchCalcTimeDerivatives(const Context& context,
                                             DerivativeOutput* derivatives) const {
  try {
    const auto& leaf = static_cast<const LeafContext&>(context);
    // A declared kernel is the derivatives on every path, as in a diagram's plan, even if a
    // subclass also overrides DoCalcTimeDerivatives(): the override is not called.
    if (derivative_kernel_ != nullptr) {
      LeafSystem::DoCalcTimeDerivatives(leaf, derivatives);
    } else {
      DoCalcTimeDerivatives(leaf, derivatives);
    }
  } catch (...) {
    internal::RethrowWithContext(
        internal::StrCat("the time derivatives of system '", GetPathName(), "'"));
  }
}

void LeafSystem::GetLeafSystems(std::vector<const LeafSystem*>* leaves) const {
  leaves->push_back(this);
}

const LeafSystem::Dependents& LeafSystem::GetDependents() const {
  std::call_once(dependents_once_, [this] { ComputeDependents(); });
  return dependents_;
}

void LeafSystem::ComputeDependents() const {
  const int n = num_cache_entries();
  dependents_.of_input.assign(num_input_ports(), {});
  dependents_.of_cache.assign(n, {});
  for (int c = 0; c < n; ++c) {
    const Prerequisites& p = cache_entries_[c]->prerequisites;
    for (int bit = 0; bit < kNumOwnSources; ++bit)
      if (p.depends_on(static_cast<Source>(1u << bit))) dependents_.of_source[bit].push_back(c);
    for (int i = 0; i < num_input_ports(); ++i)
      if (p.depends_on_input(i)) dependents_.of_input[i].push_back(c);
    for (int i : p.input_ports())
      POINCARE_THROW_UNLESS(i >= 0 && i < num_input_ports(), "LeafSystem: ",
                            cache_entries_[c]->name, " of system '", GetPathName(),
                            "' lists input port ", i, " as a prerequisite, but the system has ",
                            num_input_ports(), " inputs.");
    for (int d : p.cache_entries()) {
      POINCARE_THROW_UNLESS(d >= 0 && d < n && d != c, "LeafSystem: ", cache_entries_[c]->name,
                            " of system '", GetPathName(), "' lists cache entry ", d,
                            " as a prerequisite, which is not another entry of the system.");
      dependents_.of_cache[d].push_back(c);
    }
  }
  finalized_ = true;
}

bool LeafSystem::HasDirectFeedthrough(InputPortIndex input_port,
                                      OutputPortIndex output_port) const {
  get_input_port(input_port);
  get_output_port(output_port);
  std::vector<char> seen(num_cache_entries(), 0);
  std::function<bool(int)> depends = [&](int c) {
    if (seen[c]) return false;
    seen[c] = 1;
    const Prerequisites& p = cache_entries_[c]->prerequisites;
    if (p.depends_on_input(input_port)) return true;
    for (int d : p.cache_entries())
      if (d >= 0 && d < num_cache_entries() && depends(d)) return true;
    return false;
  };
  return depends(output_cache_index_[output_port]);
}

}  // namespace poincare
