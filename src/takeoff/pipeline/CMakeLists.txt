takeoff_add_library(pipeline
  SOURCES pose_analysis.cc frame_angles.cc recognition.cc video_analysis.cc live_analysis.cc athlete_setup.cc keypoint_file_source.cc detector_cue.cc detection_ahead.cc tracker_start.cc
  PUBLIC_LINK takeoff::io takeoff::report takeoff::biomech takeoff::body takeoff::recognize takeoff::track takeoff::vision takeoff::cue
  PRIVATE_LINK takeoff::core)
