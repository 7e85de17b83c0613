#include "takeoff/geom/camera.h"

#include <cmath>
#include <numbers>
#include <string>

#include "takeoff/core/error.h"
#include "takeoff/geom/rotation.h"

namespace takeoff {

void CameraIntrinsics::Check() const {
  CheckOption(image_width > 0, "image_width", image_width, "image_width > 0");
  CheckOption(image_height > 0, "image_height", image_height, "image_height > 0");
  CheckOption(std::isfinite(fx) && fx > 0, "fx", fx, "fx > 0");
  CheckOption(std::isfinite(fy) && fy > 0, "fy", fy, "fy > 0");
  CheckOption(std::isfinite(cx), "cx", cx, "cx finite");
  CheckOption(std::isfinite(cy), "cy", cy, "cy finite");
  for (int i = 0; i < 5; ++i) {
    CheckOption(std::isfinite(distortion[i]), "distortion[" + std::to_string(i) + "]",
                distortion[i], "finite");
  }
}

void CameraPose::Check() const {
  CheckOption(std::isfinite(height) && height > 0, "height", height, "height > 0");
  CheckOption(std::isfinite(pitch) && std::abs(pitch) < 0.5 * std::numbers::pi, "pitch", pitch,
              "|pitch| < pi/2");
  CheckOption(std::isfinite(roll), "roll", roll, "roll finite");
}

Rigid3d WorldFromCamera(const CameraPose& pose) {
  // R0: camera x -> world x, camera y (down) -> world -z, camera z -> world y.
  Eigen::Matrix3d r0;
  r0 << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  const Eigen::Quaterniond rotation = AxisRotation(Axis::kX, pose.pitch) *
                                      Eigen::Quaterniond(r0) *
                                      AxisRotation(Axis::kZ, pose.roll);
  return Rigid3d(rotation.normalized(), Eigen::Vector3d(0.0, 0.0, pose.height));
}

CameraPose CameraPoseFromWorldFromCamera(const Rigid3d& world_from_camera) {
  const Eigen::Matrix3d r = world_from_camera.rotation.toRotationMatrix();
  CameraPose pose;
  pose.height = world_from_camera.translation.z();
  // The optical axis (camera z) in the world is (0, cos pitch, sin pitch).
  pose.pitch = std::atan2(r(2, 2), r(1, 2));
  // Rx(pitch) leaves the world x row alone: x row of R0 Rz(roll) is (cos, -sin, 0).
  pose.roll = std::atan2(-r(0, 1), r(0, 0));
  return pose;
}

Eigen::Vector2d PixelToOpenCv(const Eigen::Vector2d& pixel) {
  return pixel - Eigen::Vector2d(0.5, 0.5);
}

Eigen::Vector2d PixelFromOpenCv(const Eigen::Vector2d& pixel_opencv) {
  return pixel_opencv + Eigen::Vector2d(0.5, 0.5);
}

Camera::Camera(const CameraIntrinsics& intrinsics, const Rigid3d& world_from_camera)
    : intrinsics_(intrinsics),
      world_from_camera_(world_from_camera),
      cam_from_world_(world_from_camera.Inverse()) {
  intrinsics_.Check();
  has_distortion_ = false;
  for (double c : intrinsics_.distortion) has_distortion_ = has_distortion_ || c != 0.0;
}

Camera::Camera(const CameraIntrinsics& intrinsics, const CameraPose& pose)
    : Camera(intrinsics, (pose.Check(), WorldFromCamera(pose))) {}

Eigen::Vector2d Camera::Distort(const Eigen::Vector2d& normalized,
                                Eigen::Matrix2d* d_distorted_d_normalized) const {
  const auto& dist = intrinsics_.distortion;
  const double k1 = dist[0], k2 = dist[1], p1 = dist[2], p2 = dist[3], k3 = dist[4];
  const double x = normalized.x();
  const double y = normalized.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
  const Eigen::Vector2d distorted(x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x),
                                  y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y);
  if (d_distorted_d_normalized != nullptr) {
    // d(radial)/d(r2).
    const double dr = k1 + r2 * (2.0 * k2 + 3.0 * k3 * r2);
    Eigen::Matrix2d& j = *d_distorted_d_normalized;
    j(0, 0) = radial + 2.0 * x * x * dr + 2.0 * p1 * y + 6.0 * p2 * x;
    j(0, 1) = 2.0 * x * y * dr + 2.0 * p1 * x + 2.0 * p2 * y;
    j(1, 0) = 2.0 * x * y * dr + 2.0 * p1 * x + 2.0 * p2 * y;
    j(1, 1) = radial + 2.0 * y * y * dr + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return distorted;
}

std::optional<Eigen::Vector2d> Camera::ProjectFromCamera(
    const Eigen::Vector3d& point_in_cam) const {
  if (!(point_in_cam.z() >= kMinDepth)) return std::nullopt;
  const double inv_z = 1.0 / point_in_cam.z();
  Eigen::Vector2d n(point_in_cam.x() * inv_z, point_in_cam.y() * inv_z);
  if (has_distortion_) n = Distort(n, nullptr);
  return Eigen::Vector2d(intrinsics_.fx * n.x() + intrinsics_.cx,
                         intrinsics_.fy * n.y() + intrinsics_.cy);
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& point_in_world) const {
  return ProjectFromCamera(cam_from_world_ * point_in_world);
}

bool Camera::ProjectFromCameraWithJacobian(const Eigen::Vector3d& point_in_cam,
                                           Eigen::Vector2d* pixel,
                                           Eigen::Matrix<double, 2, 3>* d_pixel_d_point) const {
  if (!(point_in_cam.z() >= kMinDepth)) return false;
  const double inv_z = 1.0 / point_in_cam.z();
  const Eigen::Vector2d n(point_in_cam.x() * inv_z, point_in_cam.y() * inv_z);
  // d(n)/d(point).
  Eigen::Matrix<double, 2, 3> dn;
  dn << inv_z, 0.0, -n.x() * inv_z, 0.0, inv_z, -n.y() * inv_z;
  Eigen::Matrix2d dd = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d distorted = has_distortion_ ? Distort(n, &dd) : n;
  if (pixel != nullptr) {
    *pixel = Eigen::Vector2d(intrinsics_.fx * distorted.x() + intrinsics_.cx,
                             intrinsics_.fy * distorted.y() + intrinsics_.cy);
  }
  if (d_pixel_d_point != nullptr) {
    Eigen::Matrix2d k = Eigen::Matrix2d::Zero();
    k(0, 0) = intrinsics_.fx;
    k(1, 1) = intrinsics_.fy;
    d_pixel_d_point->noalias() = k * dd * dn;
  }
  return true;
}

Eigen::Vector2d Camera::NormalizedFromPixel(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d target((pixel.x() - intrinsics_.cx) / intrinsics_.fx,
                               (pixel.y() - intrinsics_.cy) / intrinsics_.fy);
  if (!has_distortion_) return target;
  // Newton on Distort(n) = target, starting from the distorted coordinates.
  Eigen::Vector2d n = target;
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::Matrix2d j;
    const Eigen::Vector2d residual = Distort(n, &j) - target;
    const Eigen::Vector2d step = j.inverse() * residual;
    n -= step;
    if (step.squaredNorm() < 1e-30) break;
  }
  return n;
}

Eigen::Vector3d Camera::BackProject(const Eigen::Vector2d& pixel, double depth) const {
  const Eigen::Vector2d n = NormalizedFromPixel(pixel);
  return Eigen::Vector3d(n.x() * depth, n.y() * depth, depth);
}

Eigen::Vector3d Camera::BackProjectToWorld(const Eigen::Vector2d& pixel, double depth) const {
  return world_from_camera_ * BackProject(pixel, depth);
}

Eigen::Matrix3d Camera::OpenCvCameraMatrix() const {
  Eigen::Matrix3d k = Eigen::Matrix3d::Identity();
  k(0, 0) = intrinsics_.fx;
  k(1, 1) = intrinsics_.fy;
  k(0, 2) = intrinsics_.cx - 0.5;
  k(1, 2) = intrinsics_.cy - 0.5;
  return k;
}

}  // namespace takeoff
