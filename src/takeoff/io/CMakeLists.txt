takeoff_add_library(io
  SOURCES
    analysis_file.cc
    atomic_file.cc
    bvh.cc
    camera_file.cc
    image_sequence.cc
    json_cursor.cc
    names.cc
    video_probe.cc
    video_sink.cc
    video_source.cc
  PUBLIC_LINK takeoff::core Eigen3::Eigen ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
