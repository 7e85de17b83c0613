takeoff_add_test(body_test
  SOURCES
    skeleton_test.cc anthropometry_test.cc kinematics_test.cc mass_model_test.cc
    clone_body_test.cc projection_test.cc joint_angles_test.cc
  LINK takeoff::body)
