// MoveNet as the tracker's cue: a person's heatmaps become candidates near
// the person's joints; a frame with nobody in it gives the particles no pull.

#include "takeoff/pipeline/detector_cue.h"

#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "takeoff/body/anthropometry.h"
#include "takeoff/track/pose_scorer.h"
#include "takeoff/track/pose_space.h"
#include "tests/track/test_camera.h"

namespace takeoff::pipeline {
namespace {

constexpr const char* kBasketball = "/usr/share/doc/opencv-doc/examples/data/basketball1.png";

TEST(DetectorCue, APersonGivesCandidatesAtTheDecodedKeypointsFirst) {
  const cv::Mat photo = cv::imread(kBasketball, cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty()) << kBasketball << " missing: install opencv-doc (scripts/setup.sh)";
  DetectorCue cue{DetectorCueOptions()};
  track::KeypointEvidence evidence;
  // The player on the left (the hint is his box; the crop is 1.3 x its side).
  ASSERT_TRUE(cue.Detect(0, photo, cv::Rect(-50, 110, 300, 340), &evidence));
  const cue::Detection& detection = *cue.last();
  const auto decoded = detection.keypoints[static_cast<int>(cue::CocoKeypoint::kLeftHip)];
  const int hip = static_cast<int>(track::CueJoint::kLeftHip);
  ASSERT_GE(evidence.count[hip], 1);
  EXPECT_NEAR(evidence.candidates[hip][0].pixel.x(), decoded.x, 1e-3);
  EXPECT_NEAR(evidence.candidates[hip][0].pixel.y(), decoded.y, 1e-3);
  EXPECT_GT(decoded.score, 0.3f);
  EXPECT_GT(evidence.cell_px, 5.0f);
  for (int j = 0; j < track::kNumCueJoints; ++j) {
    for (int k = 1; k < evidence.count[j]; ++k) {
      EXPECT_LE(evidence.candidates[j][k].score, evidence.candidates[j][k - 1].score);
    }
  }
  // The face points beside the candidates: MoveNet's decoded nose, eyes and
  // ears (COCO's first five), as they are; Clear() forgets them.
  for (int f = 0; f < track::kNumFacePoints; ++f) {
    const auto& point = detection.keypoints[f];
    EXPECT_NEAR(evidence.face[f].pixel.x(), point.x, 1e-3) << f;
    EXPECT_NEAR(evidence.face[f].pixel.y(), point.y, 1e-3) << f;
    EXPECT_EQ(evidence.face[f].score, point.score) << f;
  }
  EXPECT_GT(evidence.face[static_cast<int>(track::FacePoint::kNose)].score, 0.0f);
  evidence.Clear();
  for (const auto& point : evidence.face) EXPECT_EQ(point.score, 0.0f);
}

TEST(DetectorCue, AFrameWithNobodyGivesTheParticlesNoPull) {
  const cv::Mat grey(240, 320, CV_8UC3, cv::Scalar::all(128));
  DetectorCue cue{DetectorCueOptions()};
  track::KeypointEvidence evidence;
  cue.Detect(0, grey, cv::Rect(100, 40, 120, 160), &evidence);
  for (int j = 0; j < track::kNumCueJoints; ++j) {
    if (evidence.count[j] > 0) {
      EXPECT_LT(evidence.candidates[j][0].score, 0.3f) << j;
    }
  }
  // Whatever it found costs every pose (nearly) the same.
  const Skeleton skeleton(DefaultDimensions(Athlete::Default(Sex::kFemale)));
  const track::BodySolids solids = track::MakeBodySolids(skeleton, DefaultSegmentShapes(skeleton));
  const track::PoseScorer scorer(skeleton, solids, track::test_support::TestCamera(0.0), track::ScoringOptions());
  vision::Evidence frame;
  vision::ReplaceSilhouette(cv::Mat::zeros(240, 320, CV_8UC1), &frame);
  track::FrameTarget target;
  target.Prepare(frame, 160);
  target.SetKeypoints(&evidence);
  const Pose standing = StandingPose(skeleton, 0.0, 4.5);
  PoseVector step = PoseVector::Zero();
  step[0] = 0.5;
  step[track::kJointIndex + static_cast<int>(Dof::kLeftShoulderFlexion)] = 1.5;
  step[track::kJointIndex + static_cast<int>(Dof::kRightKneeFlexion)] = 1.2;
  std::array<double, track::kMaxResiduals> residuals;
  track::FitQuality a, b;
  scorer.Residuals(standing, target, track::MotionPrior(), residuals.data(), &a);
  scorer.Residuals(track::ApplyStep(standing, step), target, track::MotionPrior(), residuals.data(), &b);
  // One real detected joint 10 px off costs about weight x score x 9.
  EXPECT_LT(std::abs(a.cue_cost - b.cue_cost), 1.0);
}

}  // namespace
}  // namespace takeoff::pipeline
