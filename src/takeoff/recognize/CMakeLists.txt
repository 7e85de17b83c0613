# The trained model is embedded into the library at build time (like de Leva's
# table in body/): the program never reads data/ at run time. Without
# data/models/recognizer.json the library has no shipped model.
set(TAKEOFF_RECOGNIZER_MODEL_FILE ${PROJECT_SOURCE_DIR}/data/models/recognizer.json)
if(EXISTS ${TAKEOFF_RECOGNIZER_MODEL_FILE})
  file(READ ${TAKEOFF_RECOGNIZER_MODEL_FILE} TAKEOFF_RECOGNIZER_JSON)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${TAKEOFF_RECOGNIZER_MODEL_FILE})
else()
  set(TAKEOFF_RECOGNIZER_JSON "")
endif()
configure_file(shipped_model.cc.in ${CMAKE_CURRENT_BINARY_DIR}/shipped_model.cc @ONLY)

takeoff_add_library(recognize
  SOURCES
    features.cc gmm.cc hmm.cc model.cc train.cc recognizer.cc motion_prior.cc
    ${CMAKE_CURRENT_BINARY_DIR}/shipped_model.cc
  PUBLIC_LINK takeoff::biomech takeoff::motion Eigen3::Eigen
  PRIVATE_LINK takeoff::body takeoff::core nlohmann_json::nlohmann_json)
