takeoff_add_test(pipeline_test
  SOURCES pose_analysis_test.cc biomech_command_test.cc analyze_command_test.cc analyze_kill_test.cc live_command_test.cc live_analysis_test.cc detector_cue_test.cc
          athlete_setup_test.cc start_rules_test.cc tracker_start_test.cc
  LINK takeoff::pipeline)
# The end-to-end test runs the built program.
add_dependencies(pipeline_test takeoff)
# Its own program: it replaces the global operator new to measure peak memory.
takeoff_add_test(pipeline_memory_test
  SOURCES long_analysis_test.cc
  LINK takeoff::pipeline takeoff::report)
