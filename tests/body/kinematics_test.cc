#include "takeoff/body/kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/clone_body.h"
#include "takeoff/geom/rotation.h"

namespace takeoff {
namespace {

Skeleton MakeSkeleton(Sex sex, double stature) {
  Athlete athlete = Athlete::Default(sex);
  athlete.stature = stature;
  return Skeleton(DefaultDimensions(athlete));
}

const Eigen::Vector3d& K(const Keypoints& k, Keypoint keypoint) {
  return k[static_cast<int>(keypoint)];
}

TEST(ForwardKinematics, ZeroPoseStandsUpright) {
  for (Sex sex : {Sex::kFemale, Sex::kMale}) {
    for (double stature : {1.45, 1.65, 1.80, 1.95}) {
      const Skeleton skeleton = MakeSkeleton(sex, stature);
      const SegmentPoses poses = ForwardKinematics(skeleton, StandingPose(skeleton));
      // Top of the head (end of the head spine) at the stature.
      const Eigen::Vector3d vertex = PointInWorld(poses, Segment::kHead,
                                                  skeleton.geometry(Segment::kHead).spine_end);
      ASSERT_NEAR(vertex.z(), stature, 1e-12);
      // Lowest point of each foot's surface on the floor.
      const CloneBody body(skeleton);
      for (Segment foot : {Segment::kLeftFoot, Segment::kRightFoot}) {
        double lowest = 1e9;
        for (int i = 0; i < CloneBody::kPointsPerSegment; ++i) {
          lowest = std::min(lowest, body.PointInWorld(poses, foot, i).z());
        }
        ASSERT_NEAR(lowest, 0.0, 1e-12);
      }
      // No surface point anywhere below the floor.
      for (int s = 0; s < kNumSegments; ++s) {
        for (int i = 0; i < CloneBody::kPointsPerSegment; ++i) {
          ASSERT_GT(body.PointInWorld(poses, static_cast<Segment>(s), i).z(), -1e-12);
        }
      }
      const Keypoints k = KeypointsFromSegmentPoses(skeleton, poses);
      EXPECT_NEAR(K(k, Keypoint::kLeftAnkle).z(), skeleton.dimension(Dimension::kAnkleHeight), 1e-12);
      EXPECT_GT(K(k, Keypoint::kLeftToe).y(), K(k, Keypoint::kLeftAnkle).y());  // feet point forward
      EXPECT_LT(K(k, Keypoint::kLeftHip).x(), K(k, Keypoint::kRightHip).x());   // left is -x
      EXPECT_LT((K(k, Keypoint::kPelvis) -
                 0.5 * (K(k, Keypoint::kLeftHip) + K(k, Keypoint::kRightHip))).norm(), 1e-12);
      EXPECT_LT((K(k, Keypoint::kNeck) -
                 0.5 * (K(k, Keypoint::kLeftShoulder) + K(k, Keypoint::kRightShoulder))).norm(), 1e-12);
      EXPECT_GT(K(k, Keypoint::kHead).z(), K(k, Keypoint::kNeck).z());
      // Wrists hang below the shoulders, straight down.
      EXPECT_NEAR(K(k, Keypoint::kLeftWrist).x(), K(k, Keypoint::kLeftShoulder).x(), 1e-12);
    }
  }
}

TEST(ForwardKinematics, PreservesBoneLengthsUnderRandomPoses) {
  const Skeleton skeleton = MakeSkeleton(Sex::kFemale, 1.62);
  const SegmentPoses standing = ForwardKinematics(skeleton, StandingPose(skeleton));
  const Keypoints k0 = KeypointsFromSegmentPoses(skeleton, standing);
  const std::array<std::pair<Keypoint, Keypoint>, 12> bones = {{
      {Keypoint::kLeftHip, Keypoint::kLeftKnee},     {Keypoint::kLeftKnee, Keypoint::kLeftAnkle},
      {Keypoint::kLeftAnkle, Keypoint::kLeftToe},    {Keypoint::kRightHip, Keypoint::kRightKnee},
      {Keypoint::kRightKnee, Keypoint::kRightAnkle}, {Keypoint::kRightAnkle, Keypoint::kRightToe},
      {Keypoint::kLeftShoulder, Keypoint::kLeftElbow}, {Keypoint::kLeftElbow, Keypoint::kLeftWrist},
      {Keypoint::kRightShoulder, Keypoint::kRightElbow}, {Keypoint::kRightElbow, Keypoint::kRightWrist},
      {Keypoint::kLeftHip, Keypoint::kRightHip},     {Keypoint::kPelvis, Keypoint::kLeftHip}}};
  std::mt19937 rng(21);
  for (int trial = 0; trial < 2000; ++trial) {
    const Pose pose = SampleRandomPose(&rng, Eigen::Vector3d(0.3, 4.0, 1.1));
    const SegmentPoses poses = ForwardKinematics(skeleton, pose);
    for (int s = 0; s < kNumSegments; ++s) {
      const Segment segment = static_cast<Segment>(s);
      ASSERT_NEAR(poses[s].rotation.norm(), 1.0, 1e-12);
      const SegmentGeometry& g = skeleton.geometry(segment);
      const double length = (PointInWorld(poses, segment, g.spine_end) -
                             PointInWorld(poses, segment, g.spine_start)).norm();
      ASSERT_NEAR(length, skeleton.SegmentLength(segment), 1e-12) << kSegmentTable[s].name;
    }
    const Keypoints k = KeypointsFromSegmentPoses(skeleton, poses);
    for (const auto& [a, b] : bones) {
      ASSERT_NEAR((K(k, a) - K(k, b)).norm(), (K(k0, a) - K(k0, b)).norm(), 1e-12)
          << kKeypointNames[static_cast<int>(a)] << "-" << kKeypointNames[static_cast<int>(b)];
    }
    ASSERT_LT((K(k, Keypoint::kPelvis) - pose.root_position).norm(), 1e-12);
  }
}

TEST(ForwardKinematics, JointSignsFollowTheAnatomicalConventions) {
  const Skeleton skeleton = MakeSkeleton(Sex::kMale, 1.75);
  const Keypoints k0 = KeypointsFromPose(skeleton, StandingPose(skeleton));
  auto moved = [&](Dof dof, double degrees, Keypoint keypoint) {
    Pose pose = StandingPose(skeleton);
    pose.angle(dof) = DegToRad(degrees);
    return Eigen::Vector3d(K(KeypointsFromPose(skeleton, pose), keypoint) - K(k0, keypoint));
  };
  EXPECT_GT(moved(Dof::kLeftHipFlexion, 30, Keypoint::kLeftKnee).y(), 0.05);     // forward
  EXPECT_GT(moved(Dof::kRightHipFlexion, 30, Keypoint::kRightKnee).y(), 0.05);
  EXPECT_LT(moved(Dof::kLeftKneeFlexion, 30, Keypoint::kLeftAnkle).y(), -0.05);  // backward
  EXPECT_LT(moved(Dof::kLeftHipAbduction, 30, Keypoint::kLeftKnee).x(), -0.05);  // to the left
  EXPECT_GT(moved(Dof::kRightHipAbduction, 30, Keypoint::kRightKnee).x(), 0.05);
  EXPECT_LT(moved(Dof::kLeftShoulderAbduction, 30, Keypoint::kLeftElbow).x(), -0.05);
  EXPECT_GT(moved(Dof::kRightShoulderAbduction, 30, Keypoint::kRightElbow).x(), 0.05);
  EXPECT_GT(moved(Dof::kLeftShoulderFlexion, 30, Keypoint::kLeftElbow).y(), 0.05);
  EXPECT_GT(moved(Dof::kRightElbowFlexion, 30, Keypoint::kRightWrist).y(), 0.05);
  EXPECT_GT(moved(Dof::kLumbarFlexion, 30, Keypoint::kNeck).y(), 0.05);           // bends forward
  EXPECT_GT(moved(Dof::kLumbarLateralFlexion, 20, Keypoint::kNeck).x(), 0.05);    // to the right
  EXPECT_GT(moved(Dof::kLumbarRotation, 20, Keypoint::kRightShoulder).y(), 0.02); // turns left
  EXPECT_GT(moved(Dof::kLeftAnkleDorsiflexion, 20, Keypoint::kLeftToe).z(), 0.02);  // toe up
  EXPECT_GT(moved(Dof::kLeftClavicleElevation, 20, Keypoint::kLeftShoulder).z(), 0.02);
  EXPECT_GT(moved(Dof::kRightClavicleElevation, 20, Keypoint::kRightShoulder).z(), 0.02);
  EXPECT_GT(moved(Dof::kLeftClavicleProtraction, 20, Keypoint::kLeftShoulder).y(), 0.02);
  EXPECT_GT(moved(Dof::kRightClavicleProtraction, 20, Keypoint::kRightShoulder).y(), 0.02);
  // Internal rotation turns the front of the thigh medially, so the shank of
  // a knee flexed 90 degrees swings laterally (the clinical sitting test).
  Pose pose = StandingPose(skeleton);
  pose.angle(Dof::kLeftKneeFlexion) = DegToRad(90);
  pose.angle(Dof::kRightKneeFlexion) = DegToRad(90);
  const Keypoints bent = KeypointsFromPose(skeleton, pose);
  pose.angle(Dof::kLeftHipRotation) = DegToRad(30);
  pose.angle(Dof::kRightHipRotation) = DegToRad(30);
  const Keypoints rotated = KeypointsFromPose(skeleton, pose);
  EXPECT_LT(K(rotated, Keypoint::kLeftAnkle).x() - K(bent, Keypoint::kLeftAnkle).x(), -0.05);
  EXPECT_GT(K(rotated, Keypoint::kRightAnkle).x() - K(bent, Keypoint::kRightAnkle).x(), 0.05);
}

TEST(PointJacobian, MatchesNumericDifferences) {
  const Skeleton skeleton = MakeSkeleton(Sex::kMale, 1.78);
  std::mt19937 rng(22);
  std::uniform_int_distribution<int> pick(0, kNumSegments - 1);
  std::normal_distribution<double> offset(0.0, 0.1);
  for (int trial = 0; trial < 300; ++trial) {
    const Pose pose = SampleRandomPose(&rng, Eigen::Vector3d(0.1, 3.5, 1.0));
    const Segment segment = static_cast<Segment>(pick(rng));
    const Eigen::Vector3d point_in_segment(offset(rng), offset(rng), offset(rng));
    const SegmentPoses poses = ForwardKinematics(skeleton, pose);
    PointPoseJacobian analytic;
    PointJacobian(pose, poses, segment, PointInWorld(poses, segment, point_in_segment), &analytic);
    const PoseVector x = pose.ToVector();
    for (int k = 0; k < kNumPoseDofs; ++k) {
      const double h = 1e-6;
      PoseVector plus = x, minus = x;
      plus[k] += h;
      minus[k] -= h;
      const Eigen::Vector3d numeric =
          (PointInWorld(ForwardKinematics(skeleton, Pose::FromVector(plus)), segment, point_in_segment) -
           PointInWorld(ForwardKinematics(skeleton, Pose::FromVector(minus)), segment, point_in_segment)) /
          (2 * h);
      ASSERT_LE((analytic.col(k) - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm()))
          << "dof column " << k << " segment " << kSegmentTable[static_cast<int>(segment)].name;
      if (k >= kNumRootDofs && !IsAncestorOrSelf(kDofTable[k - kNumRootDofs].segment, segment)) {
        ASSERT_EQ(analytic.col(k).norm(), 0.0);
      }
    }
  }
}

}  // namespace
}  // namespace takeoff
