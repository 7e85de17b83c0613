# The learned keypoint detector (MoveNet through OpenCV DNN, docs/cue.md).
takeoff_add_library(cue
  SOURCES crop.cc keypoint_detector.cc
  PUBLIC_LINK takeoff::core ${OpenCV_LIBS} opencv_dnn
  PRIVATE_LINK nlohmann_json::nlohmann_json)
# Where scripts/setup_models.sh puts the models (TAKEOFF_MODEL_DIR overrides at run time).
target_compile_definitions(takeoff_cue PRIVATE
  TAKEOFF_DEFAULT_MODEL_DIR="${PROJECT_SOURCE_DIR}/.cache/models")
