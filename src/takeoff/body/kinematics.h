#pragma once

// Forward kinematics of the skeleton: Pose -> world_from_segment for all 18
// segments, the 17 keypoints of docs/formats.md, and the analytic Jacobian of
// a point on a segment with respect to the pose. Fixed-size, no heap.

#include <array>
#include <string_view>

#include <Eigen/Core>

#include "takeoff/body/skeleton.h"
#include "takeoff/core/keypoints.h"
#include "takeoff/geom/rigid3.h"
#include "takeoff/geom/rotation.h"

namespace takeoff {

// The coordinate axis of a signed one (the joint table's rotation axes).
Axis AxisOf(SignedAxis axis);

// world_from_segment for every segment, indexed by Segment.
using SegmentPoses = std::array<Rigid3d, kNumSegments>;

// Keypoint positions, metres, indexed by Keypoint.
using Keypoints = std::array<Eigen::Vector3d, kNumKeypoints>;

// Jacobian of a world point with respect to [root position, root rotation
// vector, joint angles].
using PointPoseJacobian = Eigen::Matrix<double, 3, kNumPoseDofs>;

// parent_from_child rotation of a segment's joint for the given angles.
Eigen::Quaterniond JointRotation(Segment segment, const JointVector& joint_angles);

// world_from_segment of every segment.
void ForwardKinematics(const Skeleton& skeleton, const Pose& pose, SegmentPoses* world_from_segment);
// Same, returned by value.
SegmentPoses ForwardKinematics(const Skeleton& skeleton, const Pose& pose);

// A point fixed in a segment, in the world.
inline Eigen::Vector3d PointInWorld(const SegmentPoses& world_from_segment, Segment segment,
                                    const Eigen::Vector3d& point_in_segment) {
  return world_from_segment[static_cast<int>(segment)] * point_in_segment;
}

// The 17 keypoints (joint centres, toe tips, head centre = midpoint of the
// head spine, neck = midpoint of the shoulder joint centres).
Keypoints KeypointsFromSegmentPoses(const Skeleton& skeleton, const SegmentPoses& world_from_segment);
// Same from a pose.
Keypoints KeypointsFromPose(const Skeleton& skeleton, const Pose& pose);

// The zero pose standing at (x, y) facing world +y: soles on z = 0, vertex at
// the stature.
Pose StandingPose(const Skeleton& skeleton, double x = 0.0, double y = 0.0);

// d(point_in_world)/d(pose) for a point rigidly attached to `segment`, whose
// world position is `point_in_world`; `world_from_segment` must come from
// ForwardKinematics(skeleton, pose). Columns of DOFs that do not move the
// segment are zero.
void PointJacobian(const Pose& pose, const SegmentPoses& world_from_segment, Segment segment,
                   const Eigen::Vector3d& point_in_world, PointPoseJacobian* jacobian);

// Whether `ancestor` is `segment` or lies on its path to the root.
bool IsAncestorOrSelf(Segment ancestor, Segment segment);

}  // namespace takeoff
