takeoff_add_test(eval_test
  SOURCES evaluate_test.cc eval_command_test.cc
  LINK takeoff::eval nlohmann_json::nlohmann_json)
# The end-to-end test runs the built program.
add_dependencies(eval_test takeoff)
