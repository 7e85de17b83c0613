takeoff_add_test(apps_test
  SOURCES info_command_test.cc synth_command_test.cc
  LINK takeoff::io)
add_dependencies(apps_test takeoff)
