#pragma once
/// @file
/// internal::IsCrossing(): whether a guard value going from `before` to `after` crosses zero
/// in `direction` (guard.h: from strictly one side to zero or the other side). The one
/// definition that Guard::IsTriggered() and the Simulator's sampling share.

#include "poincare/framework/guard.h"

namespace poincare::internal {

inline bool IsCrossing(CrossingDirection direction, double before, double after) {
  const bool falling = before > 0.0 && after <= 0.0;
  const bool rising = before < 0.0 && after >= 0.0;
  switch (direction) {
    case CrossingDirection::kRising:
      return rising;
    case CrossingDirection::kFalling:
      return falling;
    case CrossingDirection::kBoth:
      return rising || falling;
  }
  return false;
}

}  // namespace poincare::internal
