# One executable per seed result (the command-line tool is in cli/).
file(GLOB _examples CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
foreach(src IN LISTS _examples)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_compile_options(${name} PRIVATE ${POINCARE_WARNING_FLAGS})
  target_link_libraries(${name} PRIVATE poincare_studies poincare_json CLI11::CLI11)
  # Each example runs in the test suite (label "examples") with its JSON report, so an
  # example that stops working fails CI.
  if(POINCARE_BUILD_TESTS)
    add_test(NAME example_${name} COMMAND ${name} --json)
    set_tests_properties(example_${name} PROPERTIES LABELS examples)
  endif()
endforeach()
# A plot's data that cannot be written (here: a file-size limit, as a full disk would) stops
# the example with the reason; gnuplot never draws a truncated file.
if(POINCARE_BUILD_TESTS)
  foreach(name IN ITEMS coupled_hoppers juggler single_hopper)
    add_test(NAME example_${name}_plot_data_that_cannot_be_written_fails
             COMMAND bash -c [=[trap '' XFSZ; ulimit -f 4; out=$("$0" --plot "$1" 2>&1); rc=$?
                               echo "$out"; [ "$rc" -ne 0 ] && grep -q -- "--plot .*: the plot.s data: writing .* failed: File too large.*; no plot written\.$" <<<"$out"]=]
                     $<TARGET_FILE:${name}> ${CMAKE_CURRENT_BINARY_DIR}/${name}_limited.png)
    set_tests_properties(example_${name}_plot_data_that_cannot_be_written_fails
                         PROPERTIES LABELS examples)
  endforeach()
endif()
# Subfolders with their own CMakeLists.txt: the testing toolkit's worked example (testing/),
# the tutorial (tutorial/), and others.
file(GLOB _subdirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir IN LISTS _subdirs)
  if(IS_DIRECTORY "${dir}" AND EXISTS "${dir}/CMakeLists.txt")
    add_subdirectory("${dir}")
  endif()
endforeach()
