#include "takeoff/track/camera_setup.h"

#include <cmath>

#include "takeoff/body/skeleton.h"
#include "takeoff/core/check.h"

namespace takeoff::track {

CameraIntrinsics IntrinsicsOf(const io::CameraFile& file) {
  CameraIntrinsics intrinsics;
  intrinsics.image_width = file.image_width;
  intrinsics.image_height = file.image_height;
  intrinsics.fx = file.fx;
  intrinsics.fy = file.fy;
  intrinsics.cx = file.cx;
  intrinsics.cy = file.cy;
  intrinsics.distortion = file.distortion.value_or(std::array<double, 5>{0, 0, 0, 0, 0});
  return intrinsics;
}

CameraIntrinsics DefaultIntrinsics(int width, int height) {
  CameraIntrinsics intrinsics;
  intrinsics.image_width = width;
  intrinsics.image_height = height;
  intrinsics.fx = intrinsics.fy = 0.5 * width / std::tan(0.5 * DegToRad(kDefaultHorizontalFovDeg));
  intrinsics.cx = 0.5 * width;
  intrinsics.cy = 0.5 * height;
  return intrinsics;
}

CameraPose PoseOf(const io::CameraFile& file) {
  TAKEOFF_CHECK(file.pose.has_value());
  CameraPose pose;
  pose.height = file.pose->height_m;
  pose.pitch = DegToRad(file.pose->pitch_deg);
  pose.roll = DegToRad(file.pose->roll_deg);
  return pose;
}

Camera CameraOf(const io::CameraFile& file) { return Camera(IntrinsicsOf(file), PoseOf(file)); }

io::CameraFile CameraFileOf(const CameraIntrinsics& intrinsics, const CameraPose& pose) {
  io::CameraFile file;
  file.image_width = intrinsics.image_width;
  file.image_height = intrinsics.image_height;
  file.fx = intrinsics.fx;
  file.fy = intrinsics.fy;
  file.cx = intrinsics.cx;
  file.cy = intrinsics.cy;
  file.distortion = intrinsics.distortion;
  file.pose = io::CameraPose{pose.height, RadToDeg(pose.pitch), RadToDeg(pose.roll)};
  return file;
}

}  // namespace takeoff::track
