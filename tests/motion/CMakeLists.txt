takeoff_add_test(motion_test
  SOURCES savitzky_golay_test.cc causal_differentiator_test.cc motion_vector_test.cc
  LINK takeoff::motion)
