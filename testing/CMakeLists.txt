# testing: the GoogleTest-based toolkit for diagram-level unit tests (poincare::testing).
if(TARGET GTest::gtest)
  poincare_add_layer(NAME poincare_testing DEPS poincare_framework GTest::gtest GTest::gmock)
endif()
