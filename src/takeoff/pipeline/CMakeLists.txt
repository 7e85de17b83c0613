takeoff_add_library(pipeline
  SOURCES pose_analysis.cc frame_angles.cc recognition.cc video_analysis.cc
  PUBLIC_LINK takeoff::io takeoff::biomech takeoff::body takeoff::recognize takeoff::track takeoff::vision
  PRIVATE_LINK takeoff::core)
