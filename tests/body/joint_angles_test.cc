#include "takeoff/body/joint_angles.h"

#include <gtest/gtest.h>

#include <random>

#include "takeoff/body/anthropometry.h"
#include "takeoff/geom/rotation.h"

namespace takeoff {
namespace {

class JointAnglesTest : public ::testing::Test {
 protected:
  double Angle(const Pose& pose, ReportedAngle angle) const {
    return JointAnglesDegFromPose(skeleton_, pose)[static_cast<int>(angle)];
  }
  Pose Standing() const { return StandingPose(skeleton_); }
  Skeleton skeleton_{DefaultDimensions(Athlete::Default(Sex::kMale))};
};

TEST_F(JointAnglesTest, StandingPoseIsAllZero) {
  const ReportedAnglesDeg angles = JointAnglesDegFromPose(skeleton_, Standing());
  for (int i = 0; i < kNumReportedAngles; ++i) {
    EXPECT_NEAR(angles[i], 0.0, 1e-9) << kReportedAngleNames[i];
  }
}

TEST_F(JointAnglesTest, SingleJointMotionsReadBackTheirAngle) {
  const struct {
    Dof dof;
    double degrees;
    ReportedAngle reported;
  } cases[] = {
      {Dof::kLeftKneeFlexion, 75, ReportedAngle::kLeftKneeFlexion},
      {Dof::kRightKneeFlexion, 120, ReportedAngle::kRightKneeFlexion},
      {Dof::kLeftElbowFlexion, 90, ReportedAngle::kLeftElbowFlexion},
      {Dof::kRightElbowFlexion, 30, ReportedAngle::kRightElbowFlexion},
      {Dof::kLeftHipFlexion, 100, ReportedAngle::kLeftHipFlexion},
      {Dof::kRightHipFlexion, -30, ReportedAngle::kRightHipFlexion},
      {Dof::kLeftShoulderFlexion, 170, ReportedAngle::kLeftShoulderFlexion},
      {Dof::kRightShoulderFlexion, -40, ReportedAngle::kRightShoulderFlexion},
      {Dof::kLeftHipAbduction, 45, ReportedAngle::kLeftHipAbduction},
      {Dof::kRightHipAbduction, 20, ReportedAngle::kRightHipAbduction},
      {Dof::kLeftShoulderAbduction, 60, ReportedAngle::kLeftShoulderAbduction},
      {Dof::kRightShoulderAbduction, -10, ReportedAngle::kRightShoulderAbduction},
  };
  for (const auto& c : cases) {
    Pose pose = Standing();
    pose.angle(c.dof) = DegToRad(c.degrees);
    EXPECT_NEAR(Angle(pose, c.reported), c.degrees, 1e-9) << kReportedAngleNames[static_cast<int>(c.reported)];
  }
}

TEST_F(JointAnglesTest, SplitAngleIsTheAngleBetweenTheThighs) {
  Pose pose = Standing();
  pose.angle(Dof::kLeftHipFlexion) = DegToRad(95);
  pose.angle(Dof::kRightHipFlexion) = DegToRad(-45);
  EXPECT_NEAR(Angle(pose, ReportedAngle::kSplitAngle), 140.0, 1e-9);
  pose = Standing();
  pose.angle(Dof::kLeftHipAbduction) = DegToRad(40);
  pose.angle(Dof::kRightHipAbduction) = DegToRad(40);
  EXPECT_NEAR(Angle(pose, ReportedAngle::kSplitAngle), 80.0, 1e-9);
}

TEST_F(JointAnglesTest, TrunkInclinationFollowsTheRootAndIgnoresHeading) {
  Pose pose = Standing();
  pose.root_rotation = DegToRad(30) * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(Angle(pose, ReportedAngle::kTrunkInclination), 30.0, 1e-9);
  // Hip flexion is relative to the trunk: unchanged by leaning the whole body.
  EXPECT_NEAR(Angle(pose, ReportedAngle::kLeftHipFlexion), 0.0, 1e-9);
}

TEST_F(JointAnglesTest, InvariantToRigidMotionAboutTheVertical) {
  std::mt19937 rng(61);
  for (int trial = 0; trial < 200; ++trial) {
    Pose pose = SampleRandomPose(&rng, Eigen::Vector3d(0, 4, 1));
    const ReportedAnglesDeg a = JointAnglesDegFromPose(skeleton_, pose);
    const Eigen::Quaterniond yaw = QuaternionFromRotationVector(Eigen::Vector3d(0, 0, 1.3));
    pose.root_rotation = RotationVectorFromQuaternion(yaw * QuaternionFromRotationVector(pose.root_rotation));
    pose.root_position += Eigen::Vector3d(2, -1, 0.5);
    const ReportedAnglesDeg b = JointAnglesDegFromPose(skeleton_, pose);
    for (int i = 0; i < kNumReportedAngles; ++i) ASSERT_NEAR(a[i], b[i], 1e-8) << kReportedAngleNames[i];
  }
}

}  // namespace
}  // namespace takeoff
