takeoff_add_library(pipeline
  SOURCES pose_analysis.cc frame_angles.cc video_analysis.cc
  PUBLIC_LINK takeoff::io takeoff::biomech takeoff::body takeoff::track takeoff::vision
  PRIVATE_LINK takeoff::core)
