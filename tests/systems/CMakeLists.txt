# The transverse controller tests use the analysis (its Riccati gains) and a model (the cart-pole).
set(_deps poincare_systems poincare_testing poincare_analysis poincare_models)
if(TARGET poincare_multibody)
  list(APPEND _deps poincare_multibody)
endif()
poincare_add_tests(DEPS ${_deps})
