#include "takeoff/track/pose_space.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace takeoff::track
