#include "takeoff/body/kinematics.h"

#include "takeoff/geom/rotation.h"

namespace takeoff {

Axis AxisOf(SignedAxis axis) {
  switch (axis) {
    case SignedAxis::kPlusX:
    case SignedAxis::kMinusX:
      return Axis::kX;
    case SignedAxis::kPlusY:
    case SignedAxis::kMinusY:
      return Axis::kY;
    default:
      return Axis::kZ;
  }
}

namespace {

double SignOf(SignedAxis axis) {
  return (axis == SignedAxis::kMinusX || axis == SignedAxis::kMinusY ||
          axis == SignedAxis::kMinusZ)
             ? -1.0
             : 1.0;
}

}  // namespace

Eigen::Quaterniond JointRotation(Segment segment, const JointVector& joint_angles) {
  const SegmentInfo& info = GetSegmentInfo(segment);
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  for (int k = 0; k < info.num_dofs; ++k) {
    const int dof = info.first_dof + k;
    const SignedAxis axis = kDofTable[dof].axis;
    rotation = rotation * AxisRotation(AxisOf(axis), SignOf(axis) * joint_angles[dof]);
  }
  return rotation;
}

void ForwardKinematics(const Skeleton& skeleton, const Pose& pose,
                       SegmentPoses* world_from_segment) {
  SegmentPoses& out = *world_from_segment;
  out[0] = Rigid3d(QuaternionFromRotationVector(pose.root_rotation), pose.root_position);
  for (int s = 1; s < kNumSegments; ++s) {
    const Segment segment = static_cast<Segment>(s);
    const Rigid3d& world_from_parent = out[static_cast<int>(kSegmentTable[s].parent)];
    out[s].rotation = world_from_parent.rotation * JointRotation(segment, pose.joint_angles);
    out[s].translation =
        world_from_parent * skeleton.geometry(segment).joint_in_parent;
  }
}

SegmentPoses ForwardKinematics(const Skeleton& skeleton, const Pose& pose) {
  SegmentPoses world_from_segment;
  ForwardKinematics(skeleton, pose, &world_from_segment);
  return world_from_segment;
}

Keypoints KeypointsFromSegmentPoses(const Skeleton& skeleton,
                                    const SegmentPoses& world_from_segment) {
  auto origin = [&](Segment s) -> Eigen::Vector3d {
    return world_from_segment[static_cast<int>(s)].translation;
  };
  Keypoints k;
  auto set = [&](Keypoint keypoint, const Eigen::Vector3d& p) { k[static_cast<int>(keypoint)] = p; };
  set(Keypoint::kPelvis, 0.5 * (origin(Segment::kLeftThigh) + origin(Segment::kRightThigh)));
  set(Keypoint::kLeftHip, origin(Segment::kLeftThigh));
  set(Keypoint::kLeftKnee, origin(Segment::kLeftShank));
  set(Keypoint::kLeftAnkle, origin(Segment::kLeftFoot));
  set(Keypoint::kLeftToe, PointInWorld(world_from_segment, Segment::kLeftFoot,
                                       skeleton.geometry(Segment::kLeftFoot).spine_end));
  set(Keypoint::kRightHip, origin(Segment::kRightThigh));
  set(Keypoint::kRightKnee, origin(Segment::kRightShank));
  set(Keypoint::kRightAnkle, origin(Segment::kRightFoot));
  set(Keypoint::kRightToe, PointInWorld(world_from_segment, Segment::kRightFoot,
                                        skeleton.geometry(Segment::kRightFoot).spine_end));
  set(Keypoint::kNeck, 0.5 * (origin(Segment::kLeftUpperArm) + origin(Segment::kRightUpperArm)));
  const SegmentGeometry& head = skeleton.geometry(Segment::kHead);
  set(Keypoint::kHead, PointInWorld(world_from_segment, Segment::kHead,
                                    0.5 * (head.spine_start + head.spine_end)));
  set(Keypoint::kLeftShoulder, origin(Segment::kLeftUpperArm));
  set(Keypoint::kLeftElbow, origin(Segment::kLeftForearm));
  set(Keypoint::kLeftWrist, origin(Segment::kLeftHand));
  set(Keypoint::kRightShoulder, origin(Segment::kRightUpperArm));
  set(Keypoint::kRightElbow, origin(Segment::kRightForearm));
  set(Keypoint::kRightWrist, origin(Segment::kRightHand));
  return k;
}

Keypoints KeypointsFromPose(const Skeleton& skeleton, const Pose& pose) {
  SegmentPoses world_from_segment;
  ForwardKinematics(skeleton, pose, &world_from_segment);
  return KeypointsFromSegmentPoses(skeleton, world_from_segment);
}

Pose StandingPose(const Skeleton& skeleton, double x, double y) {
  Pose pose;
  pose.root_position = Eigen::Vector3d(x, y, skeleton.StandingPelvisHeight());
  return pose;
}

bool IsAncestorOrSelf(Segment ancestor, Segment segment) {
  int s = static_cast<int>(segment);
  while (true) {
    if (s == static_cast<int>(ancestor)) return true;
    if (s == 0) return false;
    s = static_cast<int>(kSegmentTable[s].parent);
  }
}

void PointJacobian(const Pose& pose, const SegmentPoses& world_from_segment, Segment segment,
                   const Eigen::Vector3d& point_in_world, PointPoseJacobian* jacobian) {
  PointPoseJacobian& j = *jacobian;
  j.setZero();
  j.block<3, 3>(0, 0).setIdentity();
  // d(R(w) p)/dw = -[R(w) p]x J_l(w), with R(w) p = point - root position.
  j.block<3, 3>(0, 3).noalias() =
      -Skew(point_in_world - pose.root_position) * LeftJacobianSO3(pose.root_rotation);
  // Each joint on the path to the root turns the point about its DOF axes.
  int s = static_cast<int>(segment);
  while (s != 0) {
    const SegmentInfo& info = kSegmentTable[s];
    const Eigen::Vector3d lever = point_in_world - world_from_segment[s].translation;
    Eigen::Quaterniond rotation = world_from_segment[static_cast<int>(info.parent)].rotation;
    for (int k = 0; k < info.num_dofs; ++k) {
      const int dof = info.first_dof + k;
      const SignedAxis axis = kDofTable[dof].axis;
      const Eigen::Vector3d axis_in_world = rotation * (SignOf(axis) * AxisVector(AxisOf(axis)));
      j.col(kNumRootDofs + dof) = axis_in_world.cross(lever);
      rotation = rotation * AxisRotation(AxisOf(axis), SignOf(axis) * pose.joint_angles[dof]);
    }
    s = static_cast<int>(info.parent);
  }
}

}  // namespace takeoff
