// The tracker against evidence drawn from the model itself: the scorer
// prefers the true pose, the local fit moves towards it, the particle filter
// follows a moving body the same way with 1 and 2 threads, and a scene with
// nobody in it gives only lost frames.

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "takeoff/body/anthropometry.h"
#include "takeoff/core/error.h"
#include "takeoff/geom/rotation.h"
#include "takeoff/track/initialise.h"
#include "takeoff/track/particle_filter.h"
#include "takeoff/track/pose_space.h"
#include "takeoff/track/tracker.h"
#include "tests/track/test_world.h"

namespace takeoff::track {
namespace {

using test_support::DrawEvidence;
using test_support::TestCamera;
using test_support::kHeight;
using test_support::kWidth;
using test_support::World;

// A frame drawn from `pose` and its scoring target (which refers to the
// evidence's images, so the two live together and are not copied).
struct DrawnFrame {
  DrawnFrame(const World& world, const Pose& pose) {
    DrawEvidence(world, &pose, &evidence);
    target.Prepare(evidence, 160);
  }
  DrawnFrame(const DrawnFrame&) = delete;
  DrawnFrame& operator=(const DrawnFrame&) = delete;
  vision::Evidence evidence;
  FrameTarget target;
};

Pose TruePose(const World& world, double t = 0) {
  Pose pose = StandingPose(world.skeleton, 0.1, 4.5);
  pose.root_rotation = Eigen::Vector3d(0, 0, M_PI / 2);  // side view
  pose.angle(Dof::kLeftShoulderFlexion) = 0.6 + t;
  pose.angle(Dof::kRightShoulderFlexion) = 0.4;
  pose.angle(Dof::kLeftHipFlexion) = 0.3;
  pose.angle(Dof::kLeftKneeFlexion) = 0.5;
  pose.root_position.x() += 0.5 * t;
  return pose;
}

double KeypointError2d(const World& world, const Pose& a, const Pose& b) {
  const Keypoints ka = KeypointsFromPose(world.skeleton, a);
  const Keypoints kb = KeypointsFromPose(world.skeleton, b);
  double sum = 0;
  for (int i = 0; i < kNumKeypoints; ++i) sum += (*world.camera.Project(ka[i]) - *world.camera.Project(kb[i])).norm();
  return sum / kNumKeypoints;
}

TEST(PoseScorer, PrefersTheTruePoseToPerturbedOnes) {
  const World world;
  const Pose truth = TruePose(world);
  DrawnFrame frame(world, truth);
  FrameTarget& target = frame.target;
  ASSERT_GT(target.num_cover_samples(), 100);
  const double true_cost = world.scorer.Cost(truth, target, MotionPrior());
  for (int dof : {0, 1, 5, kJointIndex + static_cast<int>(Dof::kLeftKneeFlexion),
                  kJointIndex + static_cast<int>(Dof::kRightShoulderFlexion)}) {
    PoseVector step = PoseVector::Zero();
    step[dof] = dof < 3 ? 0.08 : 0.4;
    EXPECT_GT(world.scorer.Cost(ApplyStep(truth, step), target, MotionPrior()), true_cost) << dof;
  }
}

TEST(LocalFit, MovesAPerturbedPoseTowardsTheTruth) {
  const World world;
  const Pose truth = TruePose(world);
  DrawnFrame frame(world, truth);
  FrameTarget& target = frame.target;
  PoseVector step = PoseVector::Zero();
  step[0] = 0.12;
  step[2] = -0.05;
  step[kJointIndex + static_cast<int>(Dof::kLeftShoulderFlexion)] = 0.5;
  step[kJointIndex + static_cast<int>(Dof::kLeftKneeFlexion)] = -0.4;
  Pose pose = ApplyStep(truth, step);
  const double before = KeypointError2d(world, pose, truth);
  LocalFitWorkspace workspace;
  LocalFitOptions options;
  options.iterations = 10;
  const double start_cost = world.scorer.Cost(pose, target, MotionPrior());
  const double end_cost = LocalFit(world.scorer, target, MotionPrior(), options, &workspace, &pose);
  EXPECT_LT(end_cost, 0.3 * start_cost);
  EXPECT_LT(KeypointError2d(world, pose, truth), 0.5 * before);
}

TEST(Initialise, RecoversTheCameraHeightAndStatureFromABox) {
  World world;
  world.camera = TestCamera(0.0);  // CameraPoseFromBox assumes a level camera
  const Pose truth = StandingPose(world.skeleton, 0.0, 4.5);
  vision::Evidence evidence;
  DrawEvidence(world, &truth, &evidence);
  const cv::Rect box = evidence.status.athlete_box;
  const auto stature = StatureFromBox(world.camera, box);
  ASSERT_TRUE(stature.has_value());
  // The drawn capsules' round caps reach a head radius above the vertex.
  EXPECT_NEAR(*stature, world.skeleton.Stature() + 0.08, 0.04);
  CameraIntrinsics level = world.camera.intrinsics();
  const auto pose = CameraPoseFromBox(level, box, world.skeleton.Stature());
  ASSERT_TRUE(pose.has_value());
  EXPECT_NEAR(pose->height, 1.0, 0.05);
}

// Tracks a short synthetic motion and returns the keypoint errors per frame.
std::vector<TrackedFrame> TrackMotion(const World& world, int threads, int frames) {
  TrackerOptions options;
  options.filter.num_threads = threads;  // default particle count
  options.decision_s = 0.1;
  Tracker tracker(world.scorer, 30.0, options);
  std::vector<TrackedFrame> out;
  vision::Evidence evidence;
  for (int k = 0; k < frames; ++k) {
    const Pose truth = TruePose(world, k / 30.0);
    DrawEvidence(world, &truth, &evidence);
    tracker.Push(k, evidence, &out);
  }
  tracker.Finish(&out);
  return out;
}

TEST(Tracker, FollowsAMovingBodyAndGivesTheSameResultWithOneAndTwoThreads) {
  const World world;
  const std::vector<TrackedFrame> one = TrackMotion(world, 1, 12);
  const std::vector<TrackedFrame> two = TrackMotion(world, 2, 12);
  ASSERT_EQ(one.size(), 12u);
  ASSERT_EQ(two.size(), 12u);
  for (int k = 0; k < 12; ++k) {
    ASSERT_EQ(one[k].frame, k);
    ASSERT_EQ(one[k].status, io::FrameStatus::kTracked) << k;
    ASSERT_TRUE(one[k].pose && two[k].pose);
    EXPECT_EQ(one[k].pose->ToVector(), two[k].pose->ToVector()) << k;
    // Even the model's own silhouette leaves a side view's limb angles
    // ambiguous (an arm swinging in front of the trunk): about 5 px here,
    // the equilibria keep it there (without them 6-7 px).
    EXPECT_LT(KeypointError2d(world, *one[k].pose, TruePose(world, k / 30.0)), 6.5) << k;
  }
}

TEST(Tracker, AnEmptySceneGivesOnlyLostFramesWithoutPoses) {
  const World world;
  Tracker tracker(world.scorer, 30.0, TrackerOptions());
  std::vector<TrackedFrame> out;
  vision::Evidence evidence;
  for (int k = 0; k < 5; ++k) {
    DrawEvidence(world, nullptr, &evidence);
    tracker.Push(k, evidence, &out);
  }
  tracker.Finish(&out);
  ASSERT_EQ(out.size(), 5u);
  for (const TrackedFrame& f : out) {
    EXPECT_EQ(f.status, io::FrameStatus::kLost);
    EXPECT_FALSE(f.pose.has_value());
  }
}

TEST(Tracker, ABodyThatVanishesEndsTheTrackInLostFrames) {
  const World world;
  TrackerOptions options;
  options.filter.num_particles = 40;
  options.decision_s = 0.1;
  Tracker tracker(world.scorer, 30.0, options);
  std::vector<TrackedFrame> out;
  vision::Evidence evidence;
  for (int k = 0; k < 14; ++k) {
    const Pose truth = TruePose(world, k / 30.0);
    DrawEvidence(world, k < 8 ? &truth : nullptr, &evidence);
    tracker.Push(k, evidence, &out);
  }
  tracker.Finish(&out);
  ASSERT_EQ(out.size(), 14u);
  for (int k = 0; k < 14; ++k) {
    EXPECT_EQ(out[k].frame, k);
    EXPECT_EQ(out[k].status, k < 8 ? io::FrameStatus::kTracked : io::FrameStatus::kLost) << k;
    EXPECT_EQ(out[k].pose.has_value(), k < 8) << k;
  }
}


// The detector's view of `pose`: every cue joint's projection, one candidate
// each at full score; left and right exchanged when `swap`.
KeypointEvidence CueOf(const World& world, const Pose& pose, bool swap = false) {
  const Keypoints k = KeypointsFromPose(world.skeleton, pose);
  const Keypoint sides[][2] = {{Keypoint::kLeftShoulder, Keypoint::kRightShoulder},
                               {Keypoint::kLeftElbow, Keypoint::kRightElbow},
                               {Keypoint::kLeftWrist, Keypoint::kRightWrist},
                               {Keypoint::kLeftHip, Keypoint::kRightHip},
                               {Keypoint::kLeftKnee, Keypoint::kRightKnee},
                               {Keypoint::kLeftAnkle, Keypoint::kRightAnkle}};
  KeypointEvidence cue;
  cue.cell_px = 2;
  for (int pair = 0; pair < 6; ++pair) {
    for (int side = 0; side < 2; ++side) {
      const Keypoint seen = sides[pair][swap ? 1 - side : side];
      const auto joint = static_cast<CueJoint>(1 + 2 * pair + side);
      cue.Add(joint, world.camera.Project(k[static_cast<int>(seen)])->cast<float>(), 1.0f);
    }
  }
  return cue;
}

TEST(PoseScorer, TheOffSagittalEquilibriaWeighMoreAndANegativeWeightIsRefused) {
  const World world;
  const Pose truth = TruePose(world);
  DrawnFrame frame(world, truth);
  // The same 0.2 rad away from the equilibrium costs more in an abduction
  // (off the sagittal plane) than the plain weight gives it.
  PoseVector step = PoseVector::Zero();
  step[kJointIndex + static_cast<int>(Dof::kLeftHipAbduction)] = 0.2;
  const Pose abducted = ApplyStep(truth, step);
  ScoringOptions plain;
  plain.off_sagittal_weight = 1.0;
  const PoseScorer flat(world.skeleton, world.solids, world.camera, plain);
  const double firm_extra = world.scorer.Cost(abducted, frame.target, MotionPrior()) -
                            world.scorer.Cost(truth, frame.target, MotionPrior());
  const double flat_extra = flat.Cost(abducted, frame.target, MotionPrior()) -
                            flat.Cost(truth, frame.target, MotionPrior());
  EXPECT_GT(firm_extra, flat_extra + 0.5);
  ScoringOptions bad;
  bad.off_sagittal_weight = -1.0;
  try {
    PoseScorer refused(world.skeleton, world.solids, world.camera, bad);
    FAIL() << "a negative off_sagittal_weight was accepted";
  } catch (const InvalidOptions& error) {
    EXPECT_NE(std::string(error.what()).find("off_sagittal_weight"), std::string::npos) << error.what();
  }
}

TEST(PoseScorer, WithoutACueTheCostIsUnchanged) {
  const World world;
  const Pose truth = TruePose(world);
  PoseVector step = PoseVector::Zero();
  step[kJointIndex + static_cast<int>(Dof::kLeftKneeFlexion)] = 0.3;
  const Pose pose = ApplyStep(truth, step);
  DrawnFrame frame(world, truth);
  FrameTarget& target = frame.target;
  const double none = world.scorer.Cost(pose, target, MotionPrior());
  const KeypointEvidence empty;
  target.SetKeypoints(&empty);
  EXPECT_EQ(world.scorer.Cost(pose, target, MotionPrior()), none);
  ScoringOptions off;
  off.cue_weight = 0;
  const PoseScorer without(world.skeleton, world.solids, world.camera, off);
  const KeypointEvidence cue = CueOf(world, truth);
  target.SetKeypoints(&cue);
  EXPECT_EQ(without.Cost(pose, target, MotionPrior()), none);
  // And Prepare() forgets the last frame's detections.
  target.Prepare(frame.evidence, 160);
  EXPECT_EQ(target.keypoints(), nullptr);
}

// The support term alone: the cost of a body lifted `lift` metres off the
// floor with the term, minus the same without it.
double SupportCost(const World& world, const FrameTarget& target, double lift) {
  Pose pose = TruePose(world);
  pose.root_position.z() += lift;
  ScoringOptions off;
  off.support_weight = 0;
  const PoseScorer without(world.skeleton, world.solids, world.camera, off);
  return world.scorer.Cost(pose, target, MotionPrior()) - without.Cost(pose, target, MotionPrior());
}

TEST(PoseScorer, TheFloorHoldsAStandingBodyFirmlyButAFlightOnlyWeakly) {
  const World world;
  const Pose truth = TruePose(world);
  DrawnFrame frame(world, truth);
  FrameTarget& target = frame.target;
  EXPECT_NEAR(SupportCost(world, target, 0.0), 0.0, 1e-9);  // standing on the floor: free
  // A few centimetres off the floor cost as much as several pixels of misfit...
  const double near = SupportCost(world, target, 0.05);
  EXPECT_GT(near, 20.0);
  EXPECT_GT(SupportCost(world, target, 0.02), 2.0);
  // ...while in flight another 5 cm cost far less: the tail is heavy.
  const double far = SupportCost(world, target, 0.45) - SupportCost(world, target, 0.40);
  EXPECT_GT(far, 0.0);
  EXPECT_LT(far, 0.3 * near);
}

// Paints `pose`'s segments into the evidence's colour planes, far ones
// first so that near ones cover them: a blue shirt and head, red left limbs,
// green right ones.
void PaintColours(const World& world, const Pose& pose, vision::Evidence* evidence) {
  SegmentPoses segments;
  ForwardKinematics(world.skeleton, pose, &segments);
  ImageCapsules capsules;
  ProjectSolids(world.camera, world.solids, segments, &capsules);
  std::array<int, kNumSegments> order;
  for (int s = 0; s < kNumSegments; ++s) order[s] = s;
  auto depth = [&](int s) { return capsules[s].depth_a + capsules[s].depth_b; };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return depth(a) > depth(b); });
  for (int s : order) {
    if (!capsules[s].visible) continue;
    ImageCapsules one;
    one[s] = capsules[s];
    cv::Mat mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
    DrawCapsules(one, &mask);
    const bool left = (s >= static_cast<int>(Segment::kLeftClavicle) && s <= static_cast<int>(Segment::kLeftHand)) ||
                      (s >= static_cast<int>(Segment::kLeftThigh) && s <= static_cast<int>(Segment::kLeftFoot));
    const bool right = (s >= static_cast<int>(Segment::kRightClavicle) && s <= static_cast<int>(Segment::kRightHand)) ||
                       (s >= static_cast<int>(Segment::kRightThigh) && s <= static_cast<int>(Segment::kRightFoot));
    const float hue = left ? 0.0f : right ? 2.1f : 4.0f;
    evidence->hue.setTo(hue, mask);
    evidence->saturation.setTo(0.7f, mask);
    evidence->intensity.setTo(left ? 0.6f : right ? 0.4f : 0.5f, mask);
  }
}

TEST(PoseScorer, TheLearnedTextureTellsTheLegsApartWhereTheSilhouetteCannot) {
  const World world;
  const Pose truth = TruePose(world);
  DrawnFrame frame(world, truth);
  PaintColours(world, truth, &frame.evidence);
  FrameTarget& target = frame.target;
  target.Prepare(frame.evidence, 160);
  ScoringOptions on;
  on.region_weight = 1.0f;
  const PoseScorer textured(world.skeleton, world.solids, world.camera, on);
  ScoringOptions off;
  off.region_weight = 0;
  const PoseScorer without(world.skeleton, world.solids, world.camera, off);
  // The same stance with the bent leg on the other side: in this side view
  // nearly the same silhouette.
  Pose swapped = truth;
  std::swap(swapped.angle(Dof::kLeftHipFlexion), swapped.angle(Dof::kRightHipFlexion));
  std::swap(swapped.angle(Dof::kLeftKneeFlexion), swapped.angle(Dof::kRightKneeFlexion));
  auto extra = [&](const PoseScorer& scorer) {
    return scorer.Cost(swapped, target, MotionPrior()) - scorer.Cost(truth, target, MotionPrior());
  };
  const double blind = extra(without);
  // No texture learned (none set, or nothing seen yet): no region term.
  EXPECT_EQ(extra(textured), blind);
  BodyAppearance appearance;
  appearance.Clear();
  target.SetAppearance(&appearance);
  EXPECT_EQ(extra(textured), blind);
  // Ten frames of the true pose teach the texture; then the swap costs more.
  for (int i = 0; i < 10; ++i) textured.Observe(truth, target, 30.0f, &appearance);
  EXPECT_NEAR(appearance.colour(Segment::kLeftThigh, 1).x(), 0.7f, 1e-3f);  // red: s cos 0
  EXPECT_GT(extra(textured), blind + 20.0);
  EXPECT_EQ(extra(without), blind);
}

TEST(PoseScorer, TheCueDrawsJointsToTheDetectionsAndASwapCostsOnlyThePenalty) {
  const World world;
  const Pose truth = TruePose(world);
  DrawnFrame frame(world, truth);
  FrameTarget& target = frame.target;
  const KeypointEvidence cue = CueOf(world, truth);
  target.SetKeypoints(&cue);
  std::array<double, kMaxResiduals> residuals;
  FitQuality at_truth;
  world.scorer.Residuals(truth, target, MotionPrior(), residuals.data(), &at_truth);
  EXPECT_LT(at_truth.cue_cost, 1e-6);
  PoseVector step = PoseVector::Zero();
  step[kJointIndex + static_cast<int>(Dof::kRightShoulderFlexion)] = 0.4;
  FitQuality moved;
  world.scorer.Residuals(ApplyStep(truth, step), target, MotionPrior(), residuals.data(), &moved);
  EXPECT_GT(moved.cue_cost, 1.0);
  // Sides swapped by the detector: at most the penalty for each of the six pairs.
  const KeypointEvidence swapped = CueOf(world, truth, true);
  target.SetKeypoints(&swapped);
  FitQuality crossed;
  world.scorer.Residuals(truth, target, MotionPrior(), residuals.data(), &crossed);
  const ScoringOptions& o = world.scorer.options();
  EXPECT_LE(crossed.cue_cost, 6 * o.cue_swap_penalty * o.cue_weight * (1 + 1e-5));
  EXPECT_GT(crossed.cue_cost, 0.0);
}

// Tracks the motion with a detector that sees every frame, swapping the
// sides of every limb on frames [swap_from, swap_to).
std::vector<TrackedFrame> TrackWithCue(const World& world, int frames, int swap_from, int swap_to) {
  TrackerOptions options;
  options.filter.num_threads = 2;
  options.decision_s = 0.1;
  Tracker tracker(world.scorer, 30.0, options);
  std::vector<TrackedFrame> out;
  vision::Evidence evidence;
  for (int k = 0; k < frames; ++k) {
    const Pose truth = TruePose(world, k / 30.0);
    DrawEvidence(world, &truth, &evidence);
    const KeypointEvidence cue = CueOf(world, truth, k >= swap_from && k < swap_to);
    tracker.Push(k, evidence, &out, &cue);
  }
  tracker.Finish(&out);
  return out;
}

TEST(Tracker, KeepsTheLimbsSidesThroughADetectorThatSwapsThem) {
  const World world;
  const std::vector<TrackedFrame> out = TrackWithCue(world, 16, 5, 12);
  ASSERT_EQ(out.size(), 16u);
  for (int k = 0; k < 16; ++k) {
    ASSERT_TRUE(out[k].pose) << k;
    const Pose truth = TruePose(world, k / 30.0);
    const Keypoints t = KeypointsFromPose(world.skeleton, truth);
    const Keypoints r = KeypointsFromPose(world.skeleton, *out[k].pose);
    auto pixel = [&](const Keypoints& points, Keypoint keypoint) {
      return *world.camera.Project(points[static_cast<int>(keypoint)]);
    };
    // The tracked left wrist is where the true left wrist is, not the right.
    const double apart = (pixel(t, Keypoint::kLeftWrist) - pixel(t, Keypoint::kRightWrist)).norm();
    ASSERT_GT(apart, 6.0) << k;
    EXPECT_LT((pixel(r, Keypoint::kLeftWrist) - pixel(t, Keypoint::kLeftWrist)).norm(), 0.5 * apart) << k;
    EXPECT_LT(KeypointError2d(world, *out[k].pose, truth), 4.0) << k;
  }
}

// A side-view crouch, feet on the floor: the knees show which way it faces.
Pose CrouchPose(const World& world) {
  const Pose standing = StandingPose(world.skeleton, 0.1, 4.5);
  Pose pose = standing;
  pose.root_rotation = Eigen::Vector3d(0, 0, M_PI / 2);
  for (Dof hip : {Dof::kLeftHipFlexion, Dof::kRightHipFlexion}) pose.angle(hip) = 0.9;
  for (Dof knee : {Dof::kLeftKneeFlexion, Dof::kRightKneeFlexion}) pose.angle(knee) = 1.5;
  for (Dof ankle : {Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion}) pose.angle(ankle) = 0.5;
  pose.angle(Dof::kLumbarFlexion) = 0.3;
  const auto ankle_height = [&](const Pose& p) {
    const Keypoints k = KeypointsFromPose(world.skeleton, p);
    return std::min(k[static_cast<int>(Keypoint::kLeftAnkle)].z(), k[static_cast<int>(Keypoint::kRightAnkle)].z());
  };
  pose.root_position.z() += ankle_height(standing) - ankle_height(pose);
  return pose;
}

Eigen::Vector3d Forward(const Pose& pose) {
  return QuaternionFromRotationVector(pose.root_rotation) * Eigen::Vector3d::UnitY();
}

TEST(ParticleFilter, TurnsRoundWhenItsMirrorImageExplainsTheFrameBetter) {
  // Started facing the wrong way (the crouch's mirror image, whose knees
  // cannot bend backwards), the filter finds the true facing from its
  // mirror-image proposals; without them it stays turned round. A detector
  // sees the joints, as in the product; it calls their sides wrongly, and
  // which side it calls them must not matter.
  const World world;
  const Pose truth = CrouchPose(world);
  DrawnFrame frame(world, truth);
  const KeypointEvidence cue = CueOf(world, truth, /*swap=*/true);
  frame.target.SetKeypoints(&cue);
  Eigen::Vector3d normal = truth.root_position - world.camera.world_from_camera().translation;
  normal.z() = 0;
  const Pose wrong = MirroredPose(truth, normal.normalized(), MirrorReading::kReverseFront);
  ASSERT_LT(Forward(wrong).dot(Forward(truth)), -0.9);
  double facing[2], error[2];
  for (int run = 0; run < 2; ++run) {
    ParticleFilterOptions options;
    options.num_particles = 40;
    options.mirror_every = run == 0 ? 3 : 0;
    ParticleFilter filter(world.scorer, options, 30.0);
    filter.Reset(wrong);
    for (int t = 0; t < 7; ++t) filter.Step(t, frame.target);
    facing[run] = Forward(filter.best_pose()).dot(Forward(truth));
    error[run] = KeypointError2d(world, filter.best_pose(), truth);
  }
  EXPECT_GT(facing[0], 0.8);
  EXPECT_LT(error[0], 0.7 * error[1]);
  EXPECT_LT(facing[1], 0.0);
}

}  // namespace
}  // namespace takeoff::track
