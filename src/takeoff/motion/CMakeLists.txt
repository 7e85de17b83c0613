takeoff_add_library(motion
  SOURCES body_sample.cc savitzky_golay.cc causal_differentiator.cc motion_vector.cc
  PUBLIC_LINK takeoff::core Eigen3::Eigen)
