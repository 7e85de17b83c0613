takeoff_add_test(apps_test
  SOURCES info_command_test.cc synth_command_test.cc report_command_test.cc
          train_command_test.cc
  LINK takeoff::io takeoff::report)
add_dependencies(apps_test takeoff)
