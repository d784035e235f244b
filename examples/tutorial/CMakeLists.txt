# The tutorial (docs/tutorial.md): its program, the README's short program, the unit tests
# it teaches, and a check that the code the tutorial and the README quote is the code built
# here (label "examples", so CI runs them all).
add_executable(tutorial tutorial.cc)
add_executable(tutorial_clock clock.cc)
foreach(target IN ITEMS tutorial tutorial_clock)
  target_compile_options(${target} PRIVATE ${POINCARE_WARNING_FLAGS})
  target_link_libraries(${target} PRIVATE poincare_analysis poincare_systems)
endforeach()
if(NOT POINCARE_BUILD_TESTS)
  return()
endif()
add_test(NAME example_tutorial COMMAND tutorial)
add_test(NAME example_tutorial_clock COMMAND tutorial_clock)
foreach(doc IN ITEMS docs/tutorial.md README.md)
  string(MAKE_C_IDENTIFIER "${doc}" doc_id)
  add_test(NAME tutorial_doc_snippets_${doc_id}
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DDOC=${doc}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_snippets.cmake)
  set_tests_properties(tutorial_doc_snippets_${doc_id} PROPERTIES LABELS examples)
endforeach()
set_tests_properties(example_tutorial example_tutorial_clock PROPERTIES LABELS examples)
if(TARGET poincare_testing AND TARGET GTest::gtest_main)
  include(GoogleTest)
  add_executable(example_tutorial_test kicked_oscillator_test.cc)
  target_compile_options(example_tutorial_test PRIVATE ${POINCARE_WARNING_FLAGS})
  target_link_libraries(example_tutorial_test PRIVATE poincare_testing poincare_analysis
                        GTest::gtest_main)
  gtest_discover_tests(example_tutorial_test DISCOVERY_MODE PRE_TEST TEST_PREFIX "tutorial."
                       PROPERTIES LABELS examples)
endif()
