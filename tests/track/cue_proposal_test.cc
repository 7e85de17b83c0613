// Limbs re-aimed at the keypoint detector: a lost limb lands on its
// detection, a limb already near its detection and a frame without
// detections are left alone, and the sides follow the pose's own limbs.

#include <cmath>

#include <gtest/gtest.h>

#include "takeoff/body/anthropometry.h"
#include "takeoff/track/cue_proposal.h"
#include "tests/track/test_camera.h"

namespace takeoff::track {
namespace {

using test_support::TestCamera;

struct Scene {
  Skeleton skeleton{DefaultDimensions(Athlete::Default(Sex::kMale))};
  Camera camera = TestCamera();
};

Pose SideView(const Scene& scene) {
  Pose pose = StandingPose(scene.skeleton, 0.1, 4.5);
  pose.root_rotation = Eigen::Vector3d(0, 0, M_PI / 2);
  return pose;
}

Eigen::Vector2d Pixel(const Scene& scene, const Pose& pose, Segment segment) {
  const SegmentPoses segments = ForwardKinematics(scene.skeleton, pose);
  return *scene.camera.Project(segments[static_cast<int>(segment)].translation);
}

// The detector's view of `pose`: every limb joint, one candidate each.
KeypointEvidence DetectionsOf(const Scene& scene, const Pose& pose) {
  KeypointEvidence keypoints;
  keypoints.Clear();
  auto add = [&](CueJoint joint, Segment segment) {
    keypoints.Add(joint, Pixel(scene, pose, segment).cast<float>(), 0.9f);
  };
  add(CueJoint::kLeftKnee, Segment::kLeftShank);
  add(CueJoint::kLeftAnkle, Segment::kLeftFoot);
  add(CueJoint::kRightKnee, Segment::kRightShank);
  add(CueJoint::kRightAnkle, Segment::kRightFoot);
  add(CueJoint::kLeftElbow, Segment::kLeftForearm);
  add(CueJoint::kLeftWrist, Segment::kLeftHand);
  add(CueJoint::kRightElbow, Segment::kRightForearm);
  add(CueJoint::kRightWrist, Segment::kRightHand);
  return keypoints;
}

TEST(CueProposal, LostLegLandsOnItsDetection) {
  const Scene scene;
  // The truth: a split leap's front leg up at 80 degrees; the pose tracked so
  // far: both legs down together.
  Pose truth = SideView(scene);
  truth.angle(Dof::kLeftHipFlexion) = 1.4;
  truth.angle(Dof::kLeftKneeFlexion) = 0.1;
  Pose pose = SideView(scene);
  const KeypointEvidence detections = DetectionsOf(scene, truth);
  ASSERT_GT((Pixel(scene, pose, Segment::kLeftFoot) - Pixel(scene, truth, Segment::kLeftFoot)).norm(), 30);

  EXPECT_EQ(AimLimbsAtCue(scene.skeleton, scene.camera, detections, CueProposalOptions(), &pose), 1);
  EXPECT_LT((Pixel(scene, pose, Segment::kLeftShank) - Pixel(scene, truth, Segment::kLeftShank)).norm(), 2.0);
  EXPECT_LT((Pixel(scene, pose, Segment::kLeftFoot) - Pixel(scene, truth, Segment::kLeftFoot)).norm(), 2.0);
  EXPECT_TRUE(WithinLimits(pose));
  // The other limbs were near their detections: untouched.
  EXPECT_DOUBLE_EQ(pose.angle(Dof::kRightHipFlexion), truth.angle(Dof::kRightHipFlexion));
  EXPECT_DOUBLE_EQ(pose.angle(Dof::kLeftShoulderFlexion), truth.angle(Dof::kLeftShoulderFlexion));
}

TEST(CueProposal, NearLimbsAndNoDetectionsLeaveThePose) {
  const Scene scene;
  Pose truth = SideView(scene);
  truth.angle(Dof::kRightShoulderFlexion) = 0.5;
  Pose near = truth;
  near.angle(Dof::kRightShoulderFlexion) = 0.52;  // a pixel or two off
  const Pose before = near;
  EXPECT_EQ(AimLimbsAtCue(scene.skeleton, scene.camera, DetectionsOf(scene, truth), CueProposalOptions(), &near), 0);
  EXPECT_EQ(near.joint_angles, before.joint_angles);

  KeypointEvidence none;
  none.Clear();
  Pose far = SideView(scene);
  far.angle(Dof::kLeftHipFlexion) = 1.2;
  const Pose far_before = far;
  EXPECT_EQ(AimLimbsAtCue(scene.skeleton, scene.camera, none, CueProposalOptions(), &far), 0);
  EXPECT_EQ(far.joint_angles, far_before.joint_angles);

  // Detections the detector is unsure of are not aimed at.
  KeypointEvidence unsure = DetectionsOf(scene, truth);
  for (auto& joint : unsure.candidates) joint[0].score = 0.1f;
  EXPECT_EQ(AimLimbsAtCue(scene.skeleton, scene.camera, unsure, CueProposalOptions(), &far), 0);
}

TEST(CueProposal, SidesFollowThePoseNotTheDetectorsLabels) {
  const Scene scene;
  // Walking: left leg forward, right leg back; the detector calls them the
  // other way round. The pose has the left leg forward but not far enough.
  Pose truth = SideView(scene);
  truth.angle(Dof::kLeftHipFlexion) = 0.7;
  truth.angle(Dof::kRightHipFlexion) = -0.4;
  KeypointEvidence swapped = DetectionsOf(scene, truth);
  std::swap(swapped.candidates[static_cast<int>(CueJoint::kLeftKnee)],
            swapped.candidates[static_cast<int>(CueJoint::kRightKnee)]);
  std::swap(swapped.candidates[static_cast<int>(CueJoint::kLeftAnkle)],
            swapped.candidates[static_cast<int>(CueJoint::kRightAnkle)]);
  Pose pose = SideView(scene);
  pose.angle(Dof::kLeftHipFlexion) = 0.3;
  pose.angle(Dof::kRightHipFlexion) = -0.1;
  AimLimbsAtCue(scene.skeleton, scene.camera, swapped, CueProposalOptions(), &pose);
  EXPECT_GT(pose.angle(Dof::kLeftHipFlexion), 0.5);   // still the forward leg, now further
  EXPECT_LT(pose.angle(Dof::kRightHipFlexion), -0.2);
}

}  // namespace
}  // namespace takeoff::track
