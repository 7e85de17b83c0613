#include "takeoff/body/projection.h"

#include "takeoff/core/check.h"

namespace takeoff {

std::optional<Eigen::Vector2d> ProjectBodyPoint(const Camera& camera,
                                                const SegmentPoses& world_from_segment,
                                                Segment segment,
                                                const Eigen::Vector3d& point_in_segment) {
  // B: body -> world; C: world -> camera; I: camera -> image.
  const Eigen::Vector3d point_in_world = PointInWorld(world_from_segment, segment, point_in_segment);
  return camera.ProjectFromCamera(camera.cam_from_world() * point_in_world);
}

bool ProjectBodyPointWithJacobian(const Camera& camera, const Pose& pose,
                                  const SegmentPoses& world_from_segment, Segment segment,
                                  const Eigen::Vector3d& point_in_segment, Eigen::Vector2d* pixel,
                                  PixelPoseJacobian* d_pixel_d_pose) {
  const Eigen::Vector3d point_in_world = PointInWorld(world_from_segment, segment, point_in_segment);
  const Eigen::Vector3d point_in_cam = camera.cam_from_world() * point_in_world;
  Eigen::Matrix<double, 2, 3> d_pixel_d_cam;
  if (!camera.ProjectFromCameraWithJacobian(point_in_cam, pixel, &d_pixel_d_cam)) return false;
  if (d_pixel_d_pose != nullptr) {
    PointPoseJacobian d_world_d_pose;
    PointJacobian(pose, world_from_segment, segment, point_in_world, &d_world_d_pose);
    const Eigen::Matrix<double, 2, 3> d_pixel_d_world =
        d_pixel_d_cam * camera.cam_from_world().rotation.toRotationMatrix();
    d_pixel_d_pose->noalias() = d_pixel_d_world * d_world_d_pose;
  }
  return true;
}

void ProjectSegmentPoints(const Camera& camera, const Rigid3d& world_from_segment,
                          std::span<const Eigen::Vector3d> points_in_segment,
                          std::span<Eigen::Vector2d> pixels, std::span<uint8_t> visible) {
  TAKEOFF_DCHECK(pixels.size() == points_in_segment.size());
  TAKEOFF_DCHECK(visible.size() == points_in_segment.size());
  const Rigid3d cam_from_segment = camera.cam_from_world() * world_from_segment;
  const Eigen::Matrix3d rotation = cam_from_segment.rotation.toRotationMatrix();
  const Eigen::Vector3d& translation = cam_from_segment.translation;
  const size_t n = points_in_segment.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d point_in_cam = rotation * points_in_segment[i] + translation;
    const std::optional<Eigen::Vector2d> pixel = camera.ProjectFromCamera(point_in_cam);
    visible[i] = pixel.has_value() ? 1 : 0;
    pixels[i] = pixel.value_or(Eigen::Vector2d::Zero());
  }
}

}  // namespace takeoff
