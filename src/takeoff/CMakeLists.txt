# The library's layers, bottom to top (docs/architecture.md). A module may
# link only modules listed before it.
set(TAKEOFF_LAYERS core io geom body vision cue track motion biomech recognize synth eval report pipeline)
foreach(layer IN LISTS TAKEOFF_LAYERS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
set(TAKEOFF_LAYERS ${TAKEOFF_LAYERS} PARENT_SCOPE)
