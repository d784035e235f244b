#include "poincare/framework/guard.h"

#include "poincare/framework/crossing.h"
#include "poincare/framework/leaf_context.h"
#include "poincare/framework/leaf_system.h"

namespace poincare {

const char* to_string(CrossingDirection direction) {
  switch (direction) {
    case CrossingDirection::kRising:
      return "rising";
    case CrossingDirection::kFalling:
      return "falling";
    case CrossingDirection::kBoth:
      return "both";
  }
  return "unknown";
}

Guard::Guard(const LeafSystem* system, GuardIndex index, std::string name,
             CrossingDirection direction, Function function, Reset reset,
             GuardOptions options)
    : system_(system),
      index_(index),
      name_(std::move(name)),
      direction_(direction),
      function_(std::move(function)),
      reset_(std::move(reset)),
      options_(std::move(options)) {}

double Guard::Evaluate(const LeafContext& context) const {
  system_->ValidateContext(context, "Guard::Evaluate()");
  return IsActive(context) ? function_(context) : inactive_value();
}

bool Guard::activity_changes_only_at_events() const {
  const Prerequisites& p = options_.active_when_prerequisites;
  return !p.depends_on(Source::kTime) && !p.depends_on(Source::kContinuousState) &&
         !p.depends_on(Source::kAllInputs) && p.input_ports().empty() &&
         p.cache_entries().empty();
}

void Guard::ApplyReset(LeafContext* context) const {
  if (reset_) reset_(context);
}

bool Guard::IsTriggered(double before, double after) const {
  return internal::IsCrossing(direction_, before, after);
}

std::string Guard::GetDescription() const {
  return internal::StrCat("guard '", name_, "' of system '", system_->GetPathName(), "'");
}

}  // namespace poincare
