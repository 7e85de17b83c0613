takeoff_add_test(recognize_test
  SOURCES hmm_test.cc gmm_test.cc model_test.cc
  LINK takeoff::recognize nlohmann_json::nlohmann_json)
# End to end with the shipped model on synthetic truth (synth and pipeline
# build the fixtures).
if(TARGET takeoff_synth AND TARGET takeoff_pipeline)
  takeoff_add_test(recognize_end_to_end_test
    SOURCES recognize_end_to_end_test.cc
    LINK takeoff::recognize takeoff::pipeline takeoff::synth)
endif()
# Replaces the global operator new (counts allocations): a program of its own.
takeoff_add_test(recognize_online_allocation_test
  SOURCES online_allocation_test.cc
  LINK takeoff::recognize)
