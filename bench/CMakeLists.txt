# One Google Benchmark program per module (bench/<module>_benchmark.cc).
foreach(module IN LISTS TAKEOFF_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}_benchmark.cc AND TARGET takeoff_${module})
    takeoff_add_benchmark(${module}_benchmark SOURCES ${module}_benchmark.cc LINK takeoff::${module})
  endif()
endforeach()
# Silhouette IoU over the development set (a plain program: silhouette_accuracy out/devset).
if(TARGET takeoff_vision)
  add_executable(silhouette_accuracy silhouette_accuracy.cc)
  target_link_libraries(silhouette_accuracy PRIVATE takeoff::vision takeoff_warnings)
endif()
# Biomechanics from truth poses over the development set (a plain program: biomech_accuracy out/devset).
if(TARGET takeoff_pipeline AND TARGET takeoff_eval)
  add_executable(biomech_accuracy biomech_accuracy.cc)
  target_link_libraries(biomech_accuracy PRIVATE takeoff::pipeline takeoff::eval takeoff_warnings)
endif()
# Skill recognition over held-apart clips (a plain program: recognize_accuracy out/devset).
if(TARGET takeoff_pipeline AND TARGET takeoff_recognize)
  add_executable(recognize_accuracy recognize_accuracy.cc)
  target_link_libraries(recognize_accuracy PRIVATE takeoff::pipeline takeoff::recognize takeoff_warnings)
  # How well tracked poses measure each recognizer feature (recognize_feature_noise --analysis-dir D out/devset).
  add_executable(recognize_feature_noise recognize_feature_noise.cc)
  target_link_libraries(recognize_feature_noise PRIVATE takeoff::pipeline takeoff::recognize takeoff_warnings)
endif()
# The learned keypoint detector alone over the development set (a plain program: cue_accuracy out/devset).
if(TARGET takeoff_cue)
  add_executable(cue_accuracy cue_accuracy.cc)
  target_link_libraries(cue_accuracy PRIVATE takeoff::cue takeoff::io takeoff_warnings)
endif()
