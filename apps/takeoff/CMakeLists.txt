add_executable(takeoff
  main.cc
  analyze_command.cc
  biomech_command.cc
  eval_command.cc
  evidence_command.cc
  history_command.cc
  info_command.cc
  live_command.cc
  report_command.cc
  synth_command.cc
  train_command.cc)
target_link_libraries(takeoff PRIVATE takeoff::core takeoff::io takeoff::synth takeoff::eval takeoff::vision takeoff::pipeline takeoff::report takeoff::recognize CLI11::CLI11 takeoff_warnings)
