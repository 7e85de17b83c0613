#pragma once

// camera.json (io::CameraFile, degrees) <-> the geom camera (radians), and
// the intrinsics assumed when a video comes without camera.json.

#include "takeoff/geom/camera.h"
#include "takeoff/io/camera_file.h"

namespace takeoff::track {

// Horizontal field of view assumed without camera.json: a common phone or
// action-camera setting.
inline constexpr double kDefaultHorizontalFovDeg = 60.0;

// Intrinsics of `file`.
CameraIntrinsics IntrinsicsOf(const io::CameraFile& file);
// Pinhole, no distortion, principal point at the centre, kDefaultHorizontalFovDeg.
CameraIntrinsics DefaultIntrinsics(int width, int height);
// The pose of camera.json in radians (its pose must be present).
CameraPose PoseOf(const io::CameraFile& file);
// The camera of `file` (its pose must be present).
Camera CameraOf(const io::CameraFile& file);
// camera.json of a camera given by intrinsics and pose.
io::CameraFile CameraFileOf(const CameraIntrinsics& intrinsics, const CameraPose& pose);

}  // namespace takeoff::track
