takeoff_add_test(biomech_test
  SOURCES ballistic_test.cc com_flight_test.cc contact_test.cc rotation_test.cc jump_metrics_test.cc phases_test.cc
          what_if_test.cc flight_dynamics_test.cc flight_depth_test.cc
  LINK takeoff::biomech)
