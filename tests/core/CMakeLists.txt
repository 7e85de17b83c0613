takeoff_add_test(core_test
  SOURCES error_test.cc parallel_for_test.cc statistics_test.cc
  LINK takeoff::core)
