# Google Benchmark programs: one executable per *_benchmark.cc. They measure, they do not
# pass or fail, so they are not CTest tests. Run them from the build tree, e.g.
#   build/tests/benchmarks/framework_overhead_benchmark
file(GLOB _benchmarks CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_benchmark.cc")
set(_libs poincare_framework poincare_systems poincare_models poincare_diagrams poincare_analysis poincare_studies)
if(TARGET poincare_multibody)
  list(APPEND _libs poincare_multibody)
endif()
foreach(src IN LISTS _benchmarks)
  get_filename_component(name "${src}" NAME_WE)
  add_executable(${name} "${src}")
  target_compile_options(${name} PRIVATE ${POINCARE_WARNING_FLAGS})
  target_link_libraries(${name} PRIVATE ${_libs} benchmark::benchmark_main)
endforeach()

# The peer comparison (tests/benchmarks/peers/run_peer_benchmarks.sh): poincare against
# hand-written loops, SciPy and GNU Octave. A plain program, not a Google Benchmark one.
add_executable(peer_comparison "${CMAKE_CURRENT_SOURCE_DIR}/peers/peer_comparison.cc")
target_compile_options(peer_comparison PRIVATE ${POINCARE_WARNING_FLAGS})
target_link_libraries(peer_comparison PRIVATE ${_libs})
