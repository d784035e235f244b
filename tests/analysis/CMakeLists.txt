poincare_add_tests(DEPS poincare_studies poincare_testing poincare_json)
# The logging tests read and set glog's flags, as an application would (glog comes with Ceres).
target_link_libraries(analysis_limit_cycle_logging_test PRIVATE glog::glog)
target_link_libraries(analysis_limit_cycle_glog_application_test PRIVATE glog::glog)
