takeoff_add_library(eval
  SOURCES evaluate.cc flexion_angles.cc similarity.cc report.cc clip_set.cc
  PUBLIC_LINK takeoff::io takeoff::body Eigen3::Eigen
  PRIVATE_LINK takeoff::core nlohmann_json::nlohmann_json)
