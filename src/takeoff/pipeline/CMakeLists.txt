takeoff_add_library(pipeline
  SOURCES pose_analysis.cc frame_angles.cc
  PUBLIC_LINK takeoff::io takeoff::biomech takeoff::body
  PRIVATE_LINK takeoff::core)
