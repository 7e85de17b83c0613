// Feeds arbitrary bytes to the camera.json reader: it must return a camera or
// throw InputError, and never crash, hang or leak.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "takeoff/core/error.h"
#include "takeoff/io/camera_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const takeoff::io::CameraFile camera = takeoff::io::ParseCameraJson(text);
    // What was accepted must write and read back unchanged.
    if (takeoff::io::ParseCameraJson(takeoff::io::CameraToJsonText(camera)) != camera) {
      __builtin_trap();
    }
  } catch (const takeoff::InputError&) {
  }
  return 0;
}
