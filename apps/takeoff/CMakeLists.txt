add_executable(takeoff
  main.cc
  info_command.cc)
target_link_libraries(takeoff PRIVATE takeoff::core takeoff::io CLI11::CLI11 takeoff_warnings)
