# Helpers shared by every layer's CMakeLists.txt.

# Finds a package and, when it is missing, stops with the Debian package to install.
macro(poincare_find_dependency name debian_packages version mode)
  find_package(${name} ${version} ${mode} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "poincare: the dependency '${name}' ${version} was not found. "
      "On Debian 12 install it with: sudo apt-get install ${debian_packages}")
  endif()
endmacro()

set(POINCARE_WARNING_FLAGS -Wall -Wextra -Wpedantic)
# GCC 12 reports -Wrestrict false positives inside libstdc++'s std::string concatenation
# (GCC bug 105329); the warning is off for that compiler only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND POINCARE_WARNING_FLAGS -Wno-restrict)
endif()

# Adds one layer library from the .cc files directly in the calling folder.
#   poincare_add_layer(NAME poincare_framework DEPS <public deps...>)
function(poincare_add_layer)
  cmake_parse_arguments(ARG "" "NAME" "DEPS;SOURCES" ${ARGN})
  if(NOT ARG_SOURCES)
    file(GLOB ARG_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cc")
  endif()
  if(NOT ARG_SOURCES)
    # A layer with no compiled sources yet is header-only.
    add_library(${ARG_NAME} INTERFACE)
    target_include_directories(${ARG_NAME} INTERFACE
      $<BUILD_INTERFACE:${POINCARE_BUILD_INCLUDE_DIR}> $<INSTALL_INTERFACE:include>)
    target_link_libraries(${ARG_NAME} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(${ARG_NAME} ${ARG_SOURCES})
  add_library(poincare::${ARG_NAME} ALIAS ${ARG_NAME})
  target_include_directories(${ARG_NAME} PUBLIC
    $<BUILD_INTERFACE:${POINCARE_BUILD_INCLUDE_DIR}>
    $<INSTALL_INTERFACE:include>)
  target_compile_options(${ARG_NAME} PRIVATE ${POINCARE_WARNING_FLAGS})
  target_compile_features(${ARG_NAME} PUBLIC cxx_std_20)
  set_target_properties(${ARG_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  if(ARG_DEPS)
    target_link_libraries(${ARG_NAME} PUBLIC ${ARG_DEPS})
  endif()
endfunction()

# Adds one GoogleTest executable per *_test.cc file in the calling folder.
#   poincare_add_tests(DEPS <libs...>)
function(poincare_add_tests)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc")
  foreach(src IN LISTS tests)
    get_filename_component(stem "${src}" NAME_WE)
    get_filename_component(folder "${CMAKE_CURRENT_SOURCE_DIR}" NAME)
    set(target "${folder}_${stem}")
    add_executable(${target} "${src}")
    target_compile_options(${target} PRIVATE ${POINCARE_WARNING_FLAGS})
    target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gmock GTest::gtest_main)
    # Test models shared across the layers' suites (tests/common/).
    target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/tests")
    target_compile_definitions(${target} PRIVATE
      POINCARE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST
      PROPERTIES LABELS "${folder}" ENVIRONMENT "POINCARE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endfunction()
