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
