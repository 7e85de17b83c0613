#include "takeoff/track/pose_space.h"

#include <algorithm>

#include "takeoff/geom/rotation.h"

namespace takeoff::track {

Pose ApplyStep(const Pose& pose, const PoseVector& step) {
  Pose out;
  out.root_position = pose.root_position + step.head<3>();
  const Eigen::Quaterniond turned =
      QuaternionFromRotationVector(step.segment<3>(kRootRotationIndex)) *
      QuaternionFromRotationVector(pose.root_rotation);
  out.root_rotation = RotationVectorFromQuaternion(turned.normalized());
  for (int i = 0; i < kNumJointDofs; ++i) {
    const DofInfo& dof = kDofTable[i];
    out.joint_angles[i] = std::clamp(pose.joint_angles[i] + step[kJointIndex + i], dof.min, dof.max);
  }
  return out;
}

PoseVector Difference(const Pose& to, const Pose& from) {
  PoseVector step;
  step.head<3>() = to.root_position - from.root_position;
  Eigen::Quaterniond delta = QuaternionFromRotationVector(to.root_rotation) *
                             QuaternionFromRotationVector(from.root_rotation).conjugate();
  if (delta.w() < 0) delta.coeffs() = -delta.coeffs();
  step.segment<3>(kRootRotationIndex) = RotationVectorFromQuaternion(delta);
  step.tail<kNumJointDofs>() = to.joint_angles - from.joint_angles;
  return step;
}

}  // namespace takeoff::track
