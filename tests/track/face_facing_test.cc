// The detector's face at the start (FaceCost in track/initialise.h): it
// costs nothing without a detector or a face, prefers the facing it was
// drawn from, turns a front view's start (whose silhouette is the same from
// behind) towards where the face says when given a weight, and leaves the
// tracker's output unchanged to the bit when it has no face or no weight.

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "takeoff/body/anthropometry.h"
#include "takeoff/geom/rotation.h"
#include "takeoff/track/initialise.h"
#include "takeoff/track/tracker.h"
#include "tests/track/test_world.h"

namespace takeoff::track {
namespace {

using test_support::DrawEvidence;
using test_support::World;

// A standing pose 4 m in front of the camera, turned `heading` about the
// vertical (0 faces +y, away from the camera; pi faces it).
Pose Standing(const World& world, double heading) {
  Pose pose = StandingPose(world.skeleton, 0.0, 4.0);
  pose.root_rotation = Eigen::Vector3d(0, 0, heading);
  pose.angle(Dof::kLeftShoulderFlexion) = 0.2;
  pose.angle(Dof::kRightShoulderFlexion) = 0.2;
  return pose;
}

// A detector's face on the head of `pose`: the nose ahead of the head,
// the ears to its sides, at `score`; no body joints.
KeypointEvidence FaceOf(const World& world, const Pose& pose, float score = 0.8f) {
  const Keypoints k = KeypointsFromPose(world.skeleton, pose);
  const Eigen::Vector3d head = k[static_cast<int>(Keypoint::kHead)];
  Eigen::Vector3d forward = QuaternionFromRotationVector(pose.root_rotation) * Eigen::Vector3d::UnitY();
  forward.z() = 0;
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(forward);
  const double stature = world.skeleton.Stature();
  auto at = [&](const Eigen::Vector3d& point) { return world.camera.Project(point)->cast<float>().eval(); };
  KeypointEvidence cue;
  cue.cell_px = 2;
  cue.face[static_cast<int>(FacePoint::kNose)] = {at(head + kNoseAheadOfEars * stature * forward), score};
  cue.face[static_cast<int>(FacePoint::kLeftEar)] = {at(head + kHalfEarSpan * stature * left), score};
  cue.face[static_cast<int>(FacePoint::kRightEar)] = {at(head - kHalfEarSpan * stature * left), score};
  return cue;
}

// How far `pose`'s pelvis faces from the camera, radians (0 = straight at it).
double AngleFromCamera(const World& world, const Pose& pose) {
  Eigen::Vector3d forward = QuaternionFromRotationVector(pose.root_rotation) * Eigen::Vector3d::UnitY();
  Eigen::Vector3d to_camera = world.camera.world_from_camera().translation - pose.root_position;
  forward.z() = 0;
  to_camera.z() = 0;
  return std::acos(std::clamp(forward.normalized().dot(to_camera.normalized()), -1.0, 1.0));
}

TEST(FaceCost, IsZeroWithoutADetectorOrAFaceItIsSureOf) {
  const World world;
  const Pose pose = Standing(world, 0.3);
  const ScoringOptions scoring;
  EXPECT_EQ(FaceCost(world.camera, world.skeleton.Stature(), scoring, nullptr, pose), 0.0);
  const KeypointEvidence no_face;
  EXPECT_EQ(FaceCost(world.camera, world.skeleton.Stature(), scoring, &no_face, pose), 0.0);
  // Drawn from the opposite facing, but scored below cue_min_score.
  const KeypointEvidence unsure = FaceOf(world, Standing(world, 0.3 + M_PI), 0.5f * scoring.cue_min_score);
  EXPECT_EQ(FaceCost(world.camera, world.skeleton.Stature(), scoring, &unsure, pose), 0.0);
  const KeypointEvidence sure = FaceOf(world, Standing(world, 0.3 + M_PI));
  EXPECT_GT(FaceCost(world.camera, world.skeleton.Stature(), scoring, &sure, pose), 0.0);
}

TEST(FaceCost, PrefersTheFacingTheFaceWasSeenFromOverTheOppositeAndASideTurn) {
  const World world;
  const ScoringOptions scoring;
  const double stature = world.skeleton.Stature();
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI);
  for (int trial = 0; trial < 50; ++trial) {
    const double h = heading(rng);
    const KeypointEvidence face = FaceOf(world, Standing(world, h));
    const double right = FaceCost(world.camera, stature, scoring, &face, Standing(world, h));
    ASSERT_LT(right, FaceCost(world.camera, stature, scoring, &face, Standing(world, h + M_PI))) << h;
    ASSERT_LT(right, FaceCost(world.camera, stature, scoring, &face, Standing(world, h + M_PI / 2))) << h;
    ASSERT_LT(right, FaceCost(world.camera, stature, scoring, &face, Standing(world, h - M_PI / 2))) << h;
  }
}

// The best starting pose of the silhouette of `truth` under `keypoints`.
StartingPose BestStart(const World& world, const Pose& truth, const KeypointEvidence* keypoints,
                       double face_weight = 1) {
  vision::Evidence evidence;
  DrawEvidence(world, &truth, &evidence);
  FrameTarget target;
  target.Prepare(evidence, 160);
  target.SetKeypoints(keypoints);
  const TrackerOptions options;
  const std::vector<StartingPose> starts =
      StartingPoses(world.scorer, target, evidence.status.athlete_box, options.num_headings, options.start_fit,
                    face_weight);
  EXPECT_FALSE(starts.empty());
  return starts.empty() ? StartingPose() : starts[0];
}

TEST(StartingPoses, AFrontViewStartFacesWhereTheDetectorsFaceSays) {
  const World world;
  // Facing the camera, and facing away: the same silhouette.
  for (const double heading : {M_PI, 0.0}) {
    const Pose truth = Standing(world, heading);
    const KeypointEvidence face = FaceOf(world, truth);
    const StartingPose best = BestStart(world, truth, &face);
    EXPECT_LT(std::abs(AngleFromCamera(world, best.pose) - AngleFromCamera(world, truth)), M_PI / 4)
        << "truth heading " << heading << ", start heading " << best.heading;
    EXPECT_GE(best.face_cost, 0.0);
  }
  // The same silhouette without a face gives one answer for both: the fit's.
  const StartingPose towards = BestStart(world, Standing(world, M_PI), nullptr);
  const StartingPose away = BestStart(world, Standing(world, 0.0), nullptr);
  EXPECT_EQ(towards.face_cost, 0.0);
  EXPECT_LT(std::abs(AngleFromCamera(world, towards.pose) - AngleFromCamera(world, away.pose)), M_PI / 4);
  // At the default weight (0) a face changes nothing.
  for (const double heading : {M_PI, 0.0}) {
    const Pose truth = Standing(world, heading);
    const KeypointEvidence face = FaceOf(world, truth);
    const StartingPose with_face = BestStart(world, truth, &face, 0.0);
    EXPECT_EQ(with_face.face_cost, 0.0);
    EXPECT_EQ(with_face.pose.ToVector(), BestStart(world, truth, nullptr, 0.0).pose.ToVector());
  }
}

// Tracks a front view turning slowly, with `keypoints` every frame.
std::vector<TrackedFrame> Track(const World& world, double heading, const KeypointEvidence* keypoints,
                                double face_weight = 1) {
  TrackerOptions options;
  options.face_weight = face_weight;
  options.filter.num_particles = 40;
  options.filter.num_threads = 1;
  options.decision_s = 0.1;
  Tracker tracker(world.scorer, 30.0, options);
  std::vector<TrackedFrame> out;
  vision::Evidence evidence;
  for (int k = 0; k < 8; ++k) {
    Pose truth = Standing(world, heading + 0.01 * k);
    truth.angle(Dof::kLeftShoulderFlexion) = 0.2 + 0.03 * k;
    DrawEvidence(world, &truth, &evidence);
    tracker.Push(k, evidence, &out, keypoints);
  }
  tracker.Finish(&out);
  return out;
}

void ExpectSameTrack(const std::vector<TrackedFrame>& a, const std::vector<TrackedFrame>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].status, b[k].status) << k;
    ASSERT_EQ(a[k].pose.has_value(), b[k].pose.has_value()) << k;
    if (a[k].pose) {
      EXPECT_EQ(a[k].pose->ToVector(), b[k].pose->ToVector()) << k;
    }
  }
}

TEST(Tracker, AFaceThatSaysNothingOrWeighsNothingLeavesTheTrackUnchangedToTheBit) {
  const World world;
  const KeypointEvidence empty;
  const std::vector<TrackedFrame> without = Track(world, M_PI, nullptr);
  ExpectSameTrack(without, Track(world, M_PI, &empty));
  // A face drawn facing away, at weight 0: the same as no face at all.
  const KeypointEvidence away = FaceOf(world, Standing(world, 0.0));
  ExpectSameTrack(without, Track(world, M_PI, &away, 0.0));
}

TEST(Tracker, AFrontViewTrackFacesWhereTheDetectorsFaceSaysFromTheFirstFrame) {
  const World world;
  for (const double heading : {M_PI, 0.0}) {
    const KeypointEvidence face = FaceOf(world, Standing(world, heading));
    const std::vector<TrackedFrame> out = Track(world, heading, &face);
    ASSERT_EQ(out.size(), 8u);
    ASSERT_EQ(out[0].status, io::FrameStatus::kTracked);
    EXPECT_LT(std::abs(AngleFromCamera(world, *out[0].pose) - AngleFromCamera(world, Standing(world, heading))),
              M_PI / 4)
        << "truth heading " << heading;
  }
}

}  // namespace
}  // namespace takeoff::track
