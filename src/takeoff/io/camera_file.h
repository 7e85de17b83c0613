#pragma once

// camera.json (docs/formats.md): pinhole intrinsics in pixels, optional
// OpenCV distortion (k1, k2, p1, p2, k3) and an optional pose of the camera
// above the floor. Plain data: the geometric camera model lives in geom/.

#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace takeoff::io {

// Height and orientation of the camera relative to the floor.
struct CameraPose {
  double height_m = 0.0;   // optical centre above the floor, metres (> 0)
  double pitch_deg = 0.0;  // rotation about world x, negative looking down, in [-90, 90]
  double roll_deg = 0.0;   // rotation about the optical axis, in [-180, 180]
  bool operator==(const CameraPose&) const = default;
};

// The contents of camera.json.
struct CameraFile {
  int image_width = 0;   // pixels, 1..20000
  int image_height = 0;  // pixels, 1..20000
  double fx = 0.0;       // focal lengths, pixels (> 0)
  double fy = 0.0;
  double cx = 0.0;       // principal point, pixels (formats.md image convention)
  double cy = 0.0;
  std::optional<std::array<double, 5>> distortion;  // k1, k2, p1, p2, k3
  std::optional<CameraPose> pose;                   // absent: to be estimated
  bool operator==(const CameraFile&) const = default;
};

// Largest accepted image side, pixels.
inline constexpr int kMaxImageSide = 20000;

// Reads and validates camera.json at `path`; throws takeoff::InputError whose
// message starts with `path` and names the JSON path and the expectation.
CameraFile ReadCameraFile(const std::string& path);

// Parses and validates camera.json text; `label` starts every message.
CameraFile ParseCameraJson(std::string_view text, const std::string& label = "camera.json");

// The camera.json text of `camera` (pretty-printed, formats.md field names).
std::string CameraToJsonText(const CameraFile& camera);

// Writes camera.json atomically. Throws takeoff::LogicError when `camera`
// would not pass ReadCameraFile (a bug in the caller).
void WriteCameraFile(const std::string& path, const CameraFile& camera);

}  // namespace takeoff::io
