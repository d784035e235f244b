#include "poincare/studies/coupled_hoppers_section.h"

namespace poincare {

PoincareSection MakeCoupledHoppersSection() {
  PoincareSection s = PoincareSection::AtGuard("hopper1/bottom");
  s.AddContinuousCoordinate("hopper1/x")
      .AddDiscreteCoordinate("hopper1", 1, 0)  // x_b,1 (as recorded by the reset)
      .AddDiscreteCoordinate("hopper1", 1, 2)  // tau_1
      .AddDiscreteCoordinate("hopper1", 1, 3)  // k_1
      .AddContinuousCoordinate("hopper2/x")
      .AddContinuousCoordinate("hopper2/xdot")
      .AddDiscreteCoordinate("hopper2", 1, 0)  // x_b,2
      .AddDiscreteCoordinate("hopper2", 1, 1, DiscreteCoordinateKind::kTimeRelative)  // t_b,2
      .AddDiscreteCoordinate("hopper2", 1, 2)  // tau_2
      .AddDiscreteCoordinate("hopper2", 1, 3)  // k_2
      .AddDiscreteCoordinate("phase2", 0, 0, DiscreteCoordinateKind::kTimeRelative);  // t_c,2
  return s;
}

}  // namespace poincare
