cmake_minimum_required(VERSION 3.22)
project(poincare VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Hybrid dynamical systems as block diagrams, with limit-cycle analysis")

# The project is C++20. Files that include Simbody are compiled as C++17 in their own
# target (see systems/multibody/CMakeLists.txt and docs/architecture.md).
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(POINCARE_BUILD_TESTS "Build the GoogleTest suites" ON)
option(POINCARE_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(POINCARE_BUILD_EXAMPLES "Build the examples" ON)
option(POINCARE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(PoincareHelpers)

poincare_find_dependency(Eigen3 libeigen3-dev 3.4 CONFIG)
poincare_find_dependency(Simbody libsimbody-dev 3.7 CONFIG)
poincare_find_dependency(urdfdom liburdfdom-dev "" CONFIG)
poincare_find_dependency(Ceres libceres-dev 2.1 CONFIG)
# The command-line tool parses its arguments with CLI11 and reads and writes JSON with
# nlohmann-json (both header-only); the libraries need neither (analysis/json.h is opt in).
poincare_find_dependency(CLI11 libcli11-dev 2.1 CONFIG)
poincare_find_dependency(nlohmann_json nlohmann-json3-dev 3.2 CONFIG)
find_package(Threads REQUIRED)
if(POINCARE_BUILD_TESTS)
  poincare_find_dependency(GTest "libgtest-dev libgmock-dev" "" "")
endif()
if(POINCARE_BUILD_BENCHMARKS)
  poincare_find_dependency(benchmark libbenchmark-dev "" CONFIG)
endif()

if(POINCARE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Public headers are included as "poincare/<layer>/<file>.h", in the tree and after
# install. In the tree, <build>/include/poincare points at the source root.
set(POINCARE_BUILD_INCLUDE_DIR "${CMAKE_CURRENT_BINARY_DIR}/include")
file(MAKE_DIRECTORY "${POINCARE_BUILD_INCLUDE_DIR}")
if(NOT EXISTS "${POINCARE_BUILD_INCLUDE_DIR}/poincare")
  file(CREATE_LINK "${CMAKE_CURRENT_SOURCE_DIR}" "${POINCARE_BUILD_INCLUDE_DIR}/poincare" SYMBOLIC)
endif()

if(POINCARE_BUILD_TESTS)
  enable_testing()  # before any folder that registers tests (tests/, examples/)
  include(GoogleTest)
endif()

# Layers, each one library; dependencies point down:
#   framework <- systems <- models <- diagrams;  systems <- analysis (any diagram);
#   analysis, diagrams <- studies (the analysis of the seeds' diagrams) <- cli (the `poincare`
#   tool);  testing for users' tests.
add_subdirectory(framework)
add_subdirectory(systems)
add_subdirectory(models)
add_subdirectory(diagrams)
add_subdirectory(analysis)
add_subdirectory(studies)
# The reports' JSON (analysis/json.h, studies/json.h): header-only and opt in, so that only
# a program that includes them needs nlohmann-json; this target brings it.
add_library(poincare_json INTERFACE)
add_library(poincare::poincare_json ALIAS poincare_json)
target_link_libraries(poincare_json INTERFACE poincare_analysis nlohmann_json::nlohmann_json)
add_subdirectory(cli)
add_subdirectory(testing)
if(POINCARE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(POINCARE_BUILD_TESTS)
  add_subdirectory(tests)
endif()
include(PoincareInstall)
