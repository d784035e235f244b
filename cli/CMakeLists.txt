# The command-line tool `poincare` (cli.h), the layer above studies: a library with the
# commands (cli.cc), the registry (registry.h) and each model's or study's own entries
# (entries/), so that tests can call them, and the executable.
file(GLOB _cli_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc"
     "${CMAKE_CURRENT_SOURCE_DIR}/entries/*.cc")
list(REMOVE_ITEM _cli_sources "${CMAKE_CURRENT_SOURCE_DIR}/main.cc")
add_library(poincare_cli STATIC ${_cli_sources})
target_compile_options(poincare_cli PRIVATE ${POINCARE_WARNING_FLAGS})
target_link_libraries(poincare_cli PUBLIC poincare_studies poincare_json PRIVATE CLI11::CLI11)

add_executable(poincare main.cc)
target_compile_options(poincare PRIVATE ${POINCARE_WARNING_FLAGS})
target_link_libraries(poincare PRIVATE poincare_cli)
