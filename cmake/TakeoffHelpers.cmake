# Build helpers shared by every module, after COLMAP's COLMAP_ADD_LIBRARY:
# one folder of src/takeoff/ is one static library `takeoff_<name>` whose
# PUBLIC and PRIVATE link lines make dependencies point one way only.

add_library(takeoff_warnings INTERFACE)
target_compile_options(takeoff_warnings INTERFACE -Wall -Wextra -Wpedantic)

add_library(takeoff_sanitizers INTERFACE)
if(TAKEOFF_SANITIZE)
  target_compile_options(takeoff_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(takeoff_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

# takeoff_add_library(<name> SOURCES ... [PUBLIC_LINK ...] [PRIVATE_LINK ...])
function(takeoff_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LINK;PRIVATE_LINK" ${ARGN})
  add_library(takeoff_${name} STATIC ${ARG_SOURCES})
  add_library(takeoff::${name} ALIAS takeoff_${name})
  target_include_directories(takeoff_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/src)
  target_link_libraries(takeoff_${name}
    PUBLIC ${ARG_PUBLIC_LINK} takeoff_sanitizers
    PRIVATE ${ARG_PRIVATE_LINK} takeoff_warnings)
endfunction()

# takeoff_add_test(<name> SOURCES ... LINK ...): one GoogleTest program, each test a CTest test.
function(takeoff_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LINK} takeoff_testing GTest::gmock takeoff_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

# takeoff_add_benchmark(<name> SOURCES ... LINK ...)
function(takeoff_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})  # "bench/allocation_counter.h"
  target_link_libraries(${name} PRIVATE ${ARG_LINK} benchmark::benchmark takeoff_warnings)
endfunction()
