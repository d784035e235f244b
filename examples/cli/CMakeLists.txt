# The command-line tool `poincare` (cli.h): a library with the registry and the commands, so
# that tests can call them, and the executable.
add_library(poincare_cli STATIC cli.cc builtin_diagrams.cc)
target_compile_options(poincare_cli PRIVATE ${POINCARE_WARNING_FLAGS})
target_include_directories(poincare_cli PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(poincare_cli PUBLIC poincare_studies)

add_executable(poincare main.cc)
target_compile_options(poincare PRIVATE ${POINCARE_WARNING_FLAGS})
target_link_libraries(poincare PRIVATE poincare_cli)

# tests/analysis/cli_test.cc tests the library and runs the executable; the test target is
# made later (tests/ comes after examples/), so the link is added once the top level is done.
function(_poincare_cli_link_test)
  foreach(test IN ITEMS analysis_cli_test analysis_cli_outputs_test analysis_cli_fuzz_test)
    if(TARGET ${test})
      target_link_libraries(${test} PRIVATE poincare_cli)
      target_compile_definitions(${test} PRIVATE POINCARE_HAVE_CLI
                                 POINCARE_CLI_PATH="$<TARGET_FILE:poincare>")
      add_dependencies(${test} poincare)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY "${PROJECT_SOURCE_DIR}" CALL _poincare_cli_link_test)
