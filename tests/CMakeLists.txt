add_library(takeoff_testing INTERFACE)
target_link_libraries(takeoff_testing INTERFACE GTest::gtest_main takeoff_sanitizers)
target_include_directories(takeoff_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
# Absolute paths the tests use to find the program and the repository's data.
target_compile_definitions(takeoff_testing INTERFACE
  TAKEOFF_BINARY="$<TARGET_FILE:takeoff>"
  TAKEOFF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

foreach(dir IN LISTS TAKEOFF_LAYERS ITEMS apps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
