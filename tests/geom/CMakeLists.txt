takeoff_add_test(geom_test
  SOURCES rigid3_test.cc rotation_test.cc camera_test.cc
  LINK takeoff::geom)
