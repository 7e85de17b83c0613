takeoff_add_library(vision
  SOURCES background.cc evidence.cc export.cc
  PUBLIC_LINK takeoff::core takeoff::io ${OpenCV_LIBS})
