takeoff_add_library(geom
  SOURCES rotation.cc camera.cc
  PUBLIC_LINK takeoff::core Eigen3::Eigen)
