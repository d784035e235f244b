# An outside project that uses an installed poincare through find_package(poincare):
# a user's own hybrid system, its limit cycle, and a unit test with poincare::testing.
# Built by scripts/check_consumer.sh against `cmake --install` of the main project.
cmake_minimum_required(VERSION 3.22)
project(poincare_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(poincare 0.1 REQUIRED)
find_package(GTest REQUIRED)

add_library(kicked_ball INTERFACE)
target_include_directories(kicked_ball INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(kicked_ball_cycle kicked_ball_cycle.cc)
target_link_libraries(kicked_ball_cycle PRIVATE kicked_ball poincare::poincare_analysis)

enable_testing()
add_executable(kicked_ball_test kicked_ball_test.cc)
target_link_libraries(kicked_ball_test PRIVATE kicked_ball poincare::poincare_testing
                      poincare::poincare_analysis GTest::gtest_main)
add_test(NAME kicked_ball_test COMMAND kicked_ball_test)
