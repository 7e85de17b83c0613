takeoff_add_library(pipeline
  SOURCES pose_analysis.cc frame_angles.cc recognition.cc
  PUBLIC_LINK takeoff::io takeoff::biomech takeoff::body takeoff::recognize
  PRIVATE_LINK takeoff::core)
