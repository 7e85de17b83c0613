#pragma once

// Pinhole camera with OpenCV distortion, placed in the world frame of
// docs/formats.md.
//
// Conventions:
// - Camera frame (OpenCV): x right, y down, z forward (optical axis).
// - World frame (formats.md): origin on the floor below the optical centre,
//   z up, y = optical axis projected onto the floor, x = y cross z.
// - Pixels (formats.md, used by EVERY public function here): origin at the
//   top-left corner of the top-left pixel, so the centre of pixel (0,0) is
//   (0.5, 0.5). cx, cy are in this convention too (camera.json's cx = 160 for
//   a 320-wide image is its exact centre). A point on the optical axis
//   projects to (cx, cy). OpenCV's convention (centre of pixel (0,0) at
//   (0,0)) differs by 0.5; convert only with PixelToOpenCv / PixelFromOpenCv
//   and OpenCvCameraMatrix when calling OpenCV.
// - Distortion (k1, k2, p1, p2, k3) acts on normalised coordinates (x/z, y/z)
//   exactly as OpenCV's projectPoints.

#include <array>
#include <optional>

#include <Eigen/Core>

#include "takeoff/geom/rigid3.h"

namespace takeoff {

// Intrinsic parameters; pixels in the formats.md convention.
struct CameraIntrinsics {
  int image_width = 320;                        // pixels
  int image_height = 240;                       // pixels
  double fx = 277.1;                            // focal length, pixels
  double fy = 277.1;                            // focal length, pixels
  double cx = 160.0;                            // principal point, formats.md pixels
  double cy = 120.0;                            // principal point, formats.md pixels
  std::array<double, 5> distortion = {0, 0, 0, 0, 0};  // OpenCV k1, k2, p1, p2, k3
  // Throws InvalidOptions naming the field unless sizes and focal lengths are
  // positive and every value is finite.
  void Check() const;
};

// Camera placement as camera.json's "pose" (radians inside the code).
struct CameraPose {
  double height = 1.1;  // optical centre above the floor, metres (> 0)
  double pitch = 0.0;   // rotation of the optical axis about world x; < 0 looks down
  double roll = 0.0;    // rotation about the optical axis (camera z), right-handed
  // Throws InvalidOptions unless height > 0 and |pitch| < pi/2.
  void Check() const;
};

// world_from_camera = [Rx(pitch) * R0 * Rz(roll) | (0, 0, height)], where R0
// maps camera (x right, y down, z forward) to world (x, -z, y).
Rigid3d WorldFromCamera(const CameraPose& pose);

// Inverse of WorldFromCamera for a transform of that form (no yaw, optical
// centre above the world origin).
CameraPose CameraPoseFromWorldFromCamera(const Rigid3d& world_from_camera);

// formats.md pixel -> OpenCV pixel (subtracts 0.5 from u and v).
Eigen::Vector2d PixelToOpenCv(const Eigen::Vector2d& pixel);
// OpenCV pixel -> formats.md pixel (adds 0.5).
Eigen::Vector2d PixelFromOpenCv(const Eigen::Vector2d& pixel_opencv);

// A calibrated camera in the world. Cheap to copy; all methods const and
// thread-safe.
class Camera {
 public:
  // Points closer than this in front of the optical centre do not project, metres.
  static constexpr double kMinDepth = 1e-6;

  // Identity pose, default intrinsics.
  Camera() = default;
  // Calls intrinsics.Check().
  Camera(const CameraIntrinsics& intrinsics, const Rigid3d& world_from_camera);
  // Same, with the pose of camera.json.
  Camera(const CameraIntrinsics& intrinsics, const CameraPose& pose);

  // The intrinsic parameters.
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }
  // Camera pose in the world.
  const Rigid3d& world_from_camera() const { return world_from_camera_; }
  // Its inverse (cached).
  const Rigid3d& cam_from_world() const { return cam_from_world_; }
  // Whether any distortion coefficient is non-zero.
  bool has_distortion() const { return has_distortion_; }

  // Pixel of a point in the camera frame; nullopt when z < kMinDepth.
  std::optional<Eigen::Vector2d> ProjectFromCamera(const Eigen::Vector3d& point_in_cam) const;
  // Pixel of a point in the world frame; nullopt when behind the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_in_world) const;
  // Pixel and its analytic 2x3 Jacobian with respect to point_in_cam.
  // Returns false (outputs untouched) when z < kMinDepth.
  bool ProjectFromCameraWithJacobian(const Eigen::Vector3d& point_in_cam,
                                     Eigen::Vector2d* pixel,
                                     Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const;

  // Normalised undistorted coordinates (x/z, y/z) of a pixel (Newton
  // iterations when distorted).
  Eigen::Vector2d NormalizedFromPixel(const Eigen::Vector2d& pixel) const;
  // Point in the camera frame at depth z = `depth` that projects to `pixel`.
  Eigen::Vector3d BackProject(const Eigen::Vector2d& pixel, double depth) const;
  // Same in the world frame.
  Eigen::Vector3d BackProjectToWorld(const Eigen::Vector2d& pixel, double depth) const;

  // The OpenCV camera matrix (cx, cy shifted by -0.5).
  Eigen::Matrix3d OpenCvCameraMatrix() const;

 private:
  // Distorted normalised coordinates and optionally their 2x2 Jacobian.
  Eigen::Vector2d Distort(const Eigen::Vector2d& normalized,
                          Eigen::Matrix2d* d_distorted_d_normalized) const;

  CameraIntrinsics intrinsics_;
  Rigid3d world_from_camera_;
  Rigid3d cam_from_world_;
  bool has_distortion_ = false;
};

}  // namespace takeoff
