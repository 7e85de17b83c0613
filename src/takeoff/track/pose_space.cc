#include "takeoff/track/pose_space.h"

#include <algorithm>
#include <array>
#include <string_view>

#include "takeoff/body/kinematics.h"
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

namespace {

// Each DOF's counterpart on the other side (itself on the midline).
std::array<int, kNumJointDofs> MirrorDofs() {
  std::array<int, kNumJointDofs> mirror{};
  for (int i = 0; i < kNumJointDofs; ++i) {
    mirror[i] = i;
    const std::string_view name = kDofTable[i].name;
    if (name.size() < 2 || name[1] != '_' || (name[0] != 'l' && name[0] != 'r')) continue;
    for (int j = 0; j < kNumJointDofs; ++j) {
      const std::string_view other = kDofTable[j].name;
      if (j != i && other.size() == name.size() && other.substr(1) == name.substr(1) && other[0] != name[0]) {
        mirror[i] = j;
      }
    }
  }
  return mirror;
}

}  // namespace

Pose MirroredPose(const Pose& pose, const Eigen::Vector3d& normal, MirrorReading reading) {
  static const std::array<int, kNumJointDofs> kMirror = MirrorDofs();
  // World: M = I - 2 n n^T; body: S reflects the pelvis frame's lateral (x)
  // or forward (y) axis. M R S is a rotation again. A joint's rotation J
  // becomes S J S: about S's own axis its angle is kept, about the other
  // two negated. Left and right DOFs have mirrored axes (kDofTable), so
  // swapping sides is exchanging their values under the same rule.
  const Eigen::Matrix3d world = Eigen::Matrix3d::Identity() - 2 * normal * normal.transpose();
  const Axis kept = reading == MirrorReading::kSwapSides ? Axis::kX : Axis::kY;
  Eigen::Matrix3d body = Eigen::Matrix3d::Identity();
  body(static_cast<int>(kept), static_cast<int>(kept)) = -1;
  const Eigen::Matrix3d rotation =
      world * QuaternionFromRotationVector(pose.root_rotation).toRotationMatrix() * body;
  Pose out;
  out.root_position = pose.root_position;
  out.root_rotation = RotationVectorFromQuaternion(Eigen::Quaterniond(rotation).normalized());
  for (int i = 0; i < kNumJointDofs; ++i) {
    const bool swap = reading == MirrorReading::kSwapSides;
    const double angle = pose.joint_angles[swap ? kMirror[i] : i];
    const bool same_axis = AxisOf(kDofTable[i].axis) == kept;
    // Swapping sides keeps lateral-axis (x) rotations of paired DOFs through
    // their mirrored axes; midline DOFs follow the rule as they are.
    out.joint_angles[i] = same_axis ? angle : -angle;
    if (swap && kMirror[i] != i) out.joint_angles[i] = angle;
  }
  ClampToLimits(&out);
  return out;
}

}  // namespace takeoff::track
