#include "takeoff/track/pose_space.h"

#include <gtest/gtest.h>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/kinematics.h"
#include "takeoff/geom/rotation.h"

namespace takeoff::track {
namespace {

TEST(PoseSpace, DifferenceUndoesApplyStep) {
  Pose pose;
  pose.root_position = Eigen::Vector3d(0.3, 4.0, 0.9);
  pose.root_rotation = Eigen::Vector3d(0.2, -0.1, 2.9);  // close to a half turn
  pose.angle(Dof::kLeftKneeFlexion) = 0.7;
  PoseVector step = PoseVector::Zero();
  step.head<3>() = Eigen::Vector3d(0.01, -0.02, 0.03);
  step.segment<3>(kRootRotationIndex) = Eigen::Vector3d(0.3, 0.2, 0.25);
  step[kJointIndex + static_cast<int>(Dof::kLeftKneeFlexion)] = 0.2;
  const Pose moved = ApplyStep(pose, step);
  const PoseVector back = Difference(moved, pose);
  EXPECT_LT((back - step).norm(), 1e-9);
}

TEST(PoseSpace, StepsThroughAHalfTurnStayContinuous) {
  // A somersault passes the rotation vector's singularity at pi; steps in the
  // world frame do not notice it.
  Pose pose;
  pose.root_rotation = Eigen::Vector3d(M_PI - 0.01, 0, 0);
  PoseVector step = PoseVector::Zero();
  step[kRootRotationIndex] = 0.05;
  const Pose moved = ApplyStep(pose, step);
  EXPECT_NEAR(Difference(moved, pose)[kRootRotationIndex], 0.05, 1e-9);
}

TEST(PoseSpace, JointAnglesStayWithinTheirLimits) {
  Pose pose;
  PoseVector step = PoseVector::Zero();
  step.tail<kNumJointDofs>().setConstant(10.0);
  const Pose moved = ApplyStep(pose, step);
  for (int i = 0; i < kNumJointDofs; ++i) EXPECT_DOUBLE_EQ(moved.joint_angles[i], kDofTable[i].max);
}

// A pose with every joint bent a little either way, so that negated angles
// stay inside their limits and nothing is clamped.
Pose SlightlyBentPose() {
  Pose pose;
  pose.root_position = Eigen::Vector3d(0.4, 5.0, 0.95);
  pose.root_rotation = Eigen::Vector3d(0.1, -0.05, 1.2);
  for (int i = 0; i < kNumJointDofs; ++i) {
    const DofInfo& dof = kDofTable[i];
    const double reach = std::min(-dof.min, dof.max);  // both signs allowed up to here
    pose.joint_angles[i] = (i % 2 ? 0.6 : -0.5) * std::max(reach, 0.0);
  }
  return pose;
}

Eigen::Vector3d Reflected(const Eigen::Vector3d& point, const Eigen::Vector3d& on_plane,
                          const Eigen::Vector3d& normal) {
  return point - 2 * normal.dot(point - on_plane) * normal;
}

Keypoint OtherSide(Keypoint k) {
  switch (k) {
    case Keypoint::kLeftHip: return Keypoint::kRightHip;
    case Keypoint::kLeftKnee: return Keypoint::kRightKnee;
    case Keypoint::kLeftAnkle: return Keypoint::kRightAnkle;
    case Keypoint::kLeftToe: return Keypoint::kRightToe;
    case Keypoint::kLeftShoulder: return Keypoint::kRightShoulder;
    case Keypoint::kLeftElbow: return Keypoint::kRightElbow;
    case Keypoint::kLeftWrist: return Keypoint::kRightWrist;
    case Keypoint::kRightHip: return Keypoint::kLeftHip;
    case Keypoint::kRightKnee: return Keypoint::kLeftKnee;
    case Keypoint::kRightAnkle: return Keypoint::kLeftAnkle;
    case Keypoint::kRightToe: return Keypoint::kLeftToe;
    case Keypoint::kRightShoulder: return Keypoint::kLeftShoulder;
    case Keypoint::kRightElbow: return Keypoint::kLeftElbow;
    case Keypoint::kRightWrist: return Keypoint::kLeftWrist;
    default: return k;
  }
}

TEST(PoseSpace, SwappingSidesOfAMirrorImageKeepsEveryJointWhereTheMirrorPutsIt) {
  const Skeleton skeleton(DefaultDimensions(Athlete::Default(Sex::kFemale)));
  const Pose pose = SlightlyBentPose();
  const Eigen::Vector3d normal = Eigen::Vector3d(0.3, 1.0, 0).normalized();
  const Pose mirrored = MirroredPose(pose, normal, MirrorReading::kSwapSides);
  const Keypoints before = KeypointsFromPose(skeleton, pose);
  const Keypoints after = KeypointsFromPose(skeleton, mirrored);
  for (int k = 0; k < kNumKeypoints; ++k) {
    const Eigen::Vector3d expected = Reflected(before[k], pose.root_position, normal);
    const Eigen::Vector3d got = after[static_cast<int>(OtherSide(static_cast<Keypoint>(k)))];
    EXPECT_LT((got - expected).norm(), 1e-9) << kKeypointNames[k];
  }
}

TEST(PoseSpace, ReversingTheFrontOfAMirrorImageKeepsTheJointsButNotTheToes) {
  const Skeleton skeleton(DefaultDimensions(Athlete::Default(Sex::kFemale)));
  const Pose pose = SlightlyBentPose();
  const Eigen::Vector3d normal = Eigen::Vector3d(1.0, -0.2, 0).normalized();
  const Pose mirrored = MirroredPose(pose, normal, MirrorReading::kReverseFront);
  const Keypoints before = KeypointsFromPose(skeleton, pose);
  const Keypoints after = KeypointsFromPose(skeleton, mirrored);
  for (int k = 0; k < kNumKeypoints; ++k) {
    const Eigen::Vector3d expected = Reflected(before[k], pose.root_position, normal);
    const bool toe = k == static_cast<int>(Keypoint::kLeftToe) || k == static_cast<int>(Keypoint::kRightToe);
    if (toe) {
      // The feet point forward from the ankle: they turn round with the body.
      EXPECT_GT((after[k] - expected).norm(), 0.05) << kKeypointNames[k];
    } else {
      EXPECT_LT((after[k] - expected).norm(), 1e-6) << kKeypointNames[k];
    }
  }
}

TEST(PoseSpace, AMirrorImageOfAMirrorImageIsThePoseAgain) {
  const Pose pose = SlightlyBentPose();
  const Eigen::Vector3d normal = Eigen::Vector3d(0.2, 1.0, 0).normalized();
  for (MirrorReading reading : {MirrorReading::kSwapSides, MirrorReading::kReverseFront}) {
    const Pose twice = MirroredPose(MirroredPose(pose, normal, reading), normal, reading);
    EXPECT_LT(Difference(twice, pose).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace takeoff::track
