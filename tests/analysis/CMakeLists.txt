poincare_add_tests(DEPS poincare_studies poincare_testing)
# The logging test reads and sets glog's flags, as an application would (glog comes with Ceres).
target_link_libraries(analysis_limit_cycle_logging_test PRIVATE glog::glog)
