add_executable(takeoff
  main.cc
  eval_command.cc
  evidence_command.cc
  info_command.cc
  synth_command.cc)
target_link_libraries(takeoff PRIVATE takeoff::core takeoff::io takeoff::synth takeoff::eval takeoff::vision CLI11::CLI11 takeoff_warnings)
