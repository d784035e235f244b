# analysis: return maps, limit cycles (Ceres), Floquet multipliers, sweeps, reduced dynamics,
# transverse linearization. The top layer: uses framework, systems, models (the model-specific
# checks such as gait_check, the MultibodyModel adapter) and diagrams (the SemiQuad walker's
# walks and step-to-step cycle: semiquad_walk). Ceres stays out of its headers.
poincare_add_layer(NAME poincare_analysis DEPS poincare_diagrams)
get_target_property(_type poincare_analysis TYPE)
if(NOT _type STREQUAL "INTERFACE_LIBRARY")
  target_link_libraries(poincare_analysis PRIVATE Ceres::ceres)
endif()
