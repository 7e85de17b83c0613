# The learned keypoint detector. Needs the models of scripts/setup_models.sh
# (scripts/setup.sh runs it); without them these tests fail, saying so.
takeoff_add_test(cue_test
  SOURCES crop_test.cc keypoint_detector_test.cc
  LINK takeoff::cue)
# Parity with TensorFlow.js (tools/movenet/reference.mjs, Node); renders a synthetic clip.
takeoff_add_test(cue_parity_test
  SOURCES movenet_parity_test.cc
  LINK takeoff::cue takeoff::synth nlohmann_json::nlohmann_json)
