#pragma once
/// @file
/// The Poincare section on which the coupled hoppers' cycle (first seed, section 3.3) is a
/// fixed point, for diagrams::CoupledHoppers: hopper 1's bottom, after its reset.

#include "poincare/analysis/poincare_section.h"

namespace poincare {

/// Hopper 1's bottom guard ("hopper1/bottom", the point after its reset), with every state
/// element that differs between points of the section: hopper 1's x and the record its reset
/// writes (x_b, thrust factor tau, set-point k), hopper 2's state and record with its bottom
/// time relative to the section's time, and the time of phase 2's last crossing (relative).
/// Leaving out hopper 1's recorded x_b makes the finder converge to a point that is no cycle
/// (docs/limit_cycles.md).
PoincareSection MakeCoupledHoppersSection();

}  // namespace poincare
