#pragma once
/// @file
/// The coupled hoppers' section of map (17), hopper 1's bottom, with the coordinates of the
/// command-line tool: hopper 1's x and cycle record (x_b, tau, k), hopper 2's state and cycle
/// record with its bottom time relative to the section time, and phase 2's last crossing.
/// Shared by the benchmarks that find the hoppers' limit cycle.

#include "poincare/analysis/poincare_section.h"

namespace poincare::benchmarks {

inline PoincareSection CoupledHoppersSection() {
  PoincareSection s = PoincareSection::AtGuard("hopper1/bottom");
  s.AddContinuousCoordinate("hopper1/x")
      .AddDiscreteCoordinate("hopper1", 1, 0)
      .AddDiscreteCoordinate("hopper1", 1, 2)
      .AddDiscreteCoordinate("hopper1", 1, 3)
      .AddContinuousCoordinate("hopper2/x")
      .AddContinuousCoordinate("hopper2/xdot")
      .AddDiscreteCoordinate("hopper2", 1, 0)
      .AddDiscreteCoordinate("hopper2", 1, 1, DiscreteCoordinateKind::kTimeRelative)
      .AddDiscreteCoordinate("hopper2", 1, 2)
      .AddDiscreteCoordinate("hopper2", 1, 3)
      .AddDiscreteCoordinate("phase2", 0, 0, DiscreteCoordinateKind::kTimeRelative);
  return s;
}

}  // namespace poincare::benchmarks
