# analysis: return maps, limit cycles (Ceres), Floquet multipliers, sweeps, reduced dynamics,
# transverse linearization, for any diagram: it depends on framework and systems only (its
# applications to the seeds' diagrams are studies/). Ceres stays out of its headers.
poincare_add_layer(NAME poincare_analysis DEPS poincare_systems)
get_target_property(_type poincare_analysis TYPE)
if(NOT _type STREQUAL "INTERFACE_LIBRARY")
  target_link_libraries(poincare_analysis PRIVATE Ceres::ceres)
endif()
