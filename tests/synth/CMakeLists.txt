takeoff_add_test(synth_test
  SOURCES skill_motion_test.cc clip_test.cc bvh_motion_test.cc
  LINK takeoff::synth)
