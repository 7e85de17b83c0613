#pragma once

// The camera the tracker's tests look through: 320x240, a 60° field of
// view, 1 m above the floor, pitched down by `pitch` radians.

#include "takeoff/geom/camera.h"

namespace takeoff::track::test_support {

inline Camera TestCamera(double pitch = -0.05) {
  CameraIntrinsics intrinsics;
  intrinsics.image_width = 320;
  intrinsics.image_height = 240;
  intrinsics.fx = intrinsics.fy = 280;
  intrinsics.cx = 160;
  intrinsics.cy = 120;
  CameraPose pose;
  pose.height = 1.0;
  pose.pitch = pitch;
  return Camera(intrinsics, pose);
}

}  // namespace takeoff::track::test_support
