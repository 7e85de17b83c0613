#pragma once

// The projection chain of the paper's Equation 1,
//   p(x, b) = I(x, C(x, B(x, b))),
// B: body part -> world (forward kinematics of pose x), C: world -> camera
// (camera pose), I: camera -> image (intrinsics and distortion), with the
// analytic Jacobian of the pixel with respect to the pose
// [root position, root rotation vector, joint angles]. Pixels are in the
// docs/formats.md convention (centre of pixel (0,0) at (0.5, 0.5)).

#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "takeoff/body/kinematics.h"
#include "takeoff/body/skeleton.h"
#include "takeoff/geom/camera.h"

namespace takeoff {

// d(pixel)/d(pose).
using PixelPoseJacobian = Eigen::Matrix<double, 2, kNumPoseDofs>;

// Pixel of a point fixed in `segment`; nullopt when behind the camera.
std::optional<Eigen::Vector2d> ProjectBodyPoint(const Camera& camera,
                                                const SegmentPoses& world_from_segment,
                                                Segment segment,
                                                const Eigen::Vector3d& point_in_segment);

// Pixel and d(pixel)/d(pose); `world_from_segment` = ForwardKinematics(.., pose).
// Returns false (outputs untouched) when the point is behind the camera.
bool ProjectBodyPointWithJacobian(const Camera& camera, const Pose& pose,
                                  const SegmentPoses& world_from_segment, Segment segment,
                                  const Eigen::Vector3d& point_in_segment, Eigen::Vector2d* pixel,
                                  PixelPoseJacobian* d_pixel_d_pose);

// Projects many points of one segment (e.g. CloneBody points): pixels[i] and
// visible[i] = 1, or visible[i] = 0 behind the camera. Spans must have equal
// sizes. No allocation.
void ProjectSegmentPoints(const Camera& camera, const Rigid3d& world_from_segment,
                          std::span<const Eigen::Vector3d> points_in_segment,
                          std::span<Eigen::Vector2d> pixels, std::span<uint8_t> visible);

}  // namespace takeoff
