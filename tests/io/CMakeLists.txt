takeoff_add_test(io_test
  SOURCES
    analysis_file_test.cc
    atomic_file_test.cc
    bvh_test.cc
    camera_file_test.cc
    names_test.cc
    video_test.cc
  LINK takeoff::io)
