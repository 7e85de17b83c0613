takeoff_add_test(vision_test
  SOURCES background_test.cc evidence_test.cc vtest_footage_test.cc sports2d_footage_test.cc
  LINK takeoff::vision)
