# libFuzzer targets, one per reader of untrusted text (-DTAKEOFF_FUZZ=ON, clang only).
# Run them with scripts/run_fuzzers.sh.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "TAKEOFF_FUZZ needs clang (configure with CXX=clang++)")
endif()

set(TAKEOFF_FUZZ_TARGETS camera_json_fuzzer analysis_json_fuzzer)
foreach(target IN LISTS TAKEOFF_FUZZ_TARGETS)
  add_executable(${target} ${target}.cc)
  target_link_libraries(${target} PRIVATE takeoff::io takeoff_warnings)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
add_custom_target(fuzzers DEPENDS ${TAKEOFF_FUZZ_TARGETS})
