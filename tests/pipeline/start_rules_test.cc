// The rules that let the tracker start on an athlete who does not stand on
// the camera's floor (a box, a platform) and keep it from starting upright
// on a body the detector does not see upright: the camera estimated when the
// feet are above the horizon, the support point of a starting pose, the
// starting poses placed there, the detector's veto, and the athlete setup
// that combines them. Small synthetic silhouettes drawn from the body model.

#include <cmath>

#include <optional>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "takeoff/body/anthropometry.h"
#include "takeoff/body/kinematics.h"
#include "takeoff/pipeline/athlete_setup.h"
#include "takeoff/track/body_outline.h"
#include "takeoff/track/camera_setup.h"
#include "takeoff/track/initialise.h"
#include "takeoff/track/pose_scorer.h"
#include "takeoff/track/tracker.h"

namespace takeoff::pipeline {
namespace {

using track::CueJoint;
using track::KeypointEvidence;

constexpr int kWidth = 320;
constexpr int kHeight = 240;

CameraIntrinsics Intrinsics() {
  CameraIntrinsics intrinsics;
  intrinsics.image_width = kWidth;
  intrinsics.image_height = kHeight;
  intrinsics.fx = intrinsics.fy = 280;
  intrinsics.cx = 160;
  intrinsics.cy = 120;
  return intrinsics;
}

Camera LevelCamera(double height) {
  CameraPose pose;
  pose.height = height;
  return Camera(Intrinsics(), pose);
}

struct Body {
  Skeleton skeleton{DefaultDimensions(Athlete::Default(Sex::kFemale))};
  track::BodySolids solids = track::MakeBodySolids(skeleton, DefaultSegmentShapes(skeleton));
};

// An upright body with its soles `support_m` above the floor at (x, y).
Pose StandingOn(const Body& body, double x, double y, double support_m) {
  Pose pose = StandingPose(body.skeleton, x, y);
  pose.root_position.z() += support_m;
  return pose;
}

// Evidence whose silhouette is the projected body in `pose`.
void Draw(const Body& body, const Camera& camera, const Pose& pose, vision::Evidence* evidence) {
  cv::Mat mask = cv::Mat::zeros(kHeight, kWidth, CV_8UC1);
  SegmentPoses segments;
  ForwardKinematics(body.skeleton, pose, &segments);
  track::ImageCapsules capsules;
  track::ProjectSolids(camera, body.solids, segments, &capsules);
  track::DrawCapsules(capsules, &mask);
  vision::ReplaceSilhouette(mask, evidence);
}

// The athlete box of the body drawn in `pose`.
cv::Rect DrawnBox(const Body& body, const Camera& camera, const Pose& pose) {
  vision::Evidence evidence;
  Draw(body, camera, pose, &evidence);
  return evidence.status.athlete_box;
}

// The floor point below the middle of a box's bottom edge, if the ray meets the floor.
std::optional<Eigen::Vector3d> FloorBelow(const Camera& camera, const cv::Rect& box) {
  return track::FloorPoint(camera, Eigen::Vector2d(box.x + 0.5 * box.width, box.y + box.height));
}

// A detector's view of a body: shoulders, hips and ankles at these rows.
KeypointEvidence Detected(float shoulders, float hips, float ankles, float score = 0.8f) {
  KeypointEvidence k;
  for (CueJoint j : {CueJoint::kLeftShoulder, CueJoint::kRightShoulder}) k.Add(j, {100, shoulders}, score);
  for (CueJoint j : {CueJoint::kLeftHip, CueJoint::kRightHip}) k.Add(j, {100, hips}, score);
  for (CueJoint j : {CueJoint::kLeftAnkle, CueJoint::kRightAnkle}) k.Add(j, {100, ankles}, score);
  return k;
}

TEST(CameraPoseFromBox, FeetAboveTheHorizonPutTheCameraAtTheDefaultHeight) {
  // Feet at row 100, above the principal point (120): no level camera sees them on its floor.
  const auto raised = track::CameraPoseFromBox(Intrinsics(), cv::Rect(150, 20, 20, 80), 1.65);
  ASSERT_TRUE(raised.has_value());
  EXPECT_DOUBLE_EQ(raised->height, track::kDefaultCameraHeightM);
  // Feet below it: the height follows from the box, as before (depth 280 * 1.65 / 100).
  const auto floor = track::CameraPoseFromBox(Intrinsics(), cv::Rect(150, 100, 20, 100), 1.65);
  ASSERT_TRUE(floor.has_value());
  EXPECT_NEAR(floor->height, 80 * (280 * 1.65 / 100) / 280, 1e-9);
  EXPECT_FALSE(track::CameraPoseFromBox(Intrinsics(), cv::Rect(150, 100, 20, 1), 1.65).has_value());
}

TEST(SupportPoint, IsTheFloorPointForABodyStandingOnTheFloor) {
  const Body body;
  const Camera camera = LevelCamera(1.0);
  const cv::Rect box = DrawnBox(body, camera, StandingOn(body, 0.2, 5.0, 0.0));
  const auto support = track::SupportPoint(camera, box, body.skeleton.Stature());
  const auto floor = FloorBelow(camera, box);
  ASSERT_TRUE(support && floor);
  EXPECT_EQ(support->z(), 0.0);
  EXPECT_NEAR((*support - *floor).norm(), 0.0, 1e-9);
  EXPECT_NEAR(support->y(), 5.0, 0.25);
}

TEST(SupportPoint, FindsARaisedSupportWhereTheFeetAreAboveTheHorizon) {
  const Body body;
  const Camera camera = LevelCamera(1.5);
  for (double support_m : {1.6, 2.0}) {
    const cv::Rect box = DrawnBox(body, camera, StandingOn(body, -0.3, 6.0, support_m));
    ASSERT_LT(box.y + box.height, 120) << support_m;  // the feet above the horizon
    ASSERT_FALSE(FloorBelow(camera, box));
    const auto support = track::SupportPoint(camera, box, body.skeleton.Stature());
    ASSERT_TRUE(support.has_value()) << support_m;
    // The drawn outline's round caps reach past the vertex and the soles: a few per cent of depth.
    EXPECT_NEAR(support->z(), support_m, 0.15) << support_m;
    EXPECT_NEAR(support->y(), 6.0, 0.5) << support_m;
    EXPECT_NEAR(support->x(), -0.3, 0.1) << support_m;
  }
}

TEST(SupportPoint, FindsARaisedSupportBelowTheHorizonWhenTheFloorPointIsTooFar) {
  // Camera 1 m up, the body on a 0.6 m platform 4 m away: its feet's ray
  // meets the floor at 10 m, where its box would be a 2.5 m body.
  const Body body;
  const Camera camera = LevelCamera(1.0);
  const cv::Rect box = DrawnBox(body, camera, StandingOn(body, 0.0, 4.0, 0.6));
  ASSERT_TRUE(FloorBelow(camera, box));
  const auto support = track::SupportPoint(camera, box, body.skeleton.Stature());
  ASSERT_TRUE(support.has_value());
  EXPECT_NEAR(support->z(), 0.6, 0.1);
  EXPECT_NEAR(support->y(), 4.0, 0.3);
  // A body assumed tall enough for that box at the floor point stays on the floor.
  const auto floor = track::SupportPoint(camera, box, body.skeleton.Stature() * 2.5);
  ASSERT_TRUE(floor.has_value());
  EXPECT_EQ(floor->z(), 0.0);
}

TEST(StartingPoses, StandTheBodyOnARaisedSupport) {
  const Body body;
  const Camera camera = LevelCamera(1.5);
  const track::PoseScorer scorer(body.skeleton, body.solids, camera, track::ScoringOptions());
  const Pose truth = StandingOn(body, 0.1, 6.0, 1.8);
  vision::Evidence evidence;
  Draw(body, camera, truth, &evidence);
  track::FrameTarget target;
  target.Prepare(evidence, 160);
  const track::TrackerOptions options;
  const auto starts = track::StartingPoses(scorer, target, evidence.status.athlete_box, 4, options.start_fit);
  ASSERT_FALSE(starts.empty());
  EXPECT_NEAR(starts[0].pose.root_position.z(), truth.root_position.z(), 0.15);
  EXPECT_NEAR(starts[0].pose.root_position.y(), truth.root_position.y(), 0.5);
  track::FitQuality quality;
  std::array<double, track::kMaxResiduals> residuals;
  scorer.Residuals(starts[0].pose, target, track::MotionPrior(), residuals.data(), &quality);
  EXPECT_GT(track::ConfidenceOf(quality), options.start_confidence);
}

TEST(StartingPoses, NoneWhereTheDetectorDoesNotSeeAnUprightBody) {
  const Body body;
  const Camera camera = LevelCamera(1.0);
  const track::PoseScorer scorer(body.skeleton, body.solids, camera, track::ScoringOptions());
  vision::Evidence evidence;
  Draw(body, camera, StandingOn(body, 0.0, 5.0, 0.0), &evidence);
  track::FrameTarget target;
  target.Prepare(evidence, 160);
  const KeypointEvidence tucked = Detected(80, 130, 125);  // the ankles up at the hips
  target.SetKeypoints(&tucked);
  const track::TrackerOptions options;
  EXPECT_TRUE(track::StartingPoses(scorer, target, evidence.status.athlete_box, 2, options.start_fit).empty());
  const KeypointEvidence upright = Detected(80, 130, 210);
  target.SetKeypoints(&upright);
  EXPECT_EQ(track::StartingPoses(scorer, target, evidence.status.athlete_box, 2, options.start_fit).size(), 2u);
}

TEST(DetectorAllowsUprightStart, OnlyWhenAbsentSilentOrSureOfAnUprightBody) {
  EXPECT_TRUE(track::DetectorAllowsUprightStart(nullptr));
  const KeypointEvidence nothing;
  EXPECT_TRUE(track::DetectorAllowsUprightStart(&nothing));  // saw nothing at all
  const KeypointEvidence standing = Detected(60, 110, 190);
  EXPECT_TRUE(track::DetectorAllowsUprightStart(&standing));
  const KeypointEvidence squat = Detected(60, 110, 160);  // ankles one trunk drop below the hips
  EXPECT_TRUE(track::DetectorAllowsUprightStart(&squat));
  const KeypointEvidence unsure = Detected(60, 110, 190, 0.2f);  // a blurred tumble
  EXPECT_FALSE(track::DetectorAllowsUprightStart(&unsure));
  const KeypointEvidence tuck = Detected(60, 110, 120);
  EXPECT_FALSE(track::DetectorAllowsUprightStart(&tuck));
  const KeypointEvidence inverted = Detected(190, 110, 60);
  EXPECT_FALSE(track::DetectorAllowsUprightStart(&inverted));
  KeypointEvidence no_ankles = Detected(60, 110, 190);
  no_ankles.count[static_cast<int>(CueJoint::kLeftAnkle)] = 0;
  no_ankles.count[static_cast<int>(CueJoint::kRightAnkle)] = 0;
  EXPECT_FALSE(track::DetectorAllowsUprightStart(&no_ankles));
  // Ankles placed but scored low (small, dark feet) under a sure trunk: allowed.
  KeypointEvidence faint_feet = Detected(60, 110, 190);
  for (CueJoint j : {CueJoint::kLeftAnkle, CueJoint::kRightAnkle}) {
    faint_feet.candidates[static_cast<int>(j)][0].score = 0.15f;
  }
  EXPECT_TRUE(track::DetectorAllowsUprightStart(&faint_feet));
  // A sure trunk above faint ankles that are not below it: a tuck.
  KeypointEvidence faint_tuck = Detected(60, 110, 115);
  for (CueJoint j : {CueJoint::kLeftAnkle, CueJoint::kRightAnkle}) {
    faint_tuck.candidates[static_cast<int>(j)][0].score = 0.15f;
  }
  EXPECT_FALSE(track::DetectorAllowsUprightStart(&faint_tuck));
  // One sure side of a pair is enough.
  KeypointEvidence one_side = Detected(60, 110, 190);
  one_side.candidates[static_cast<int>(CueJoint::kRightShoulder)][0].score = 0.05f;
  one_side.candidates[static_cast<int>(CueJoint::kRightHip)][0].score = 0.05f;
  EXPECT_TRUE(track::DetectorAllowsUprightStart(&one_side));
}

TEST(AthleteSetupFrom, EstimatesACameraBelowAnAthleteOnABox) {
  const Body body;
  const Camera truth = LevelCamera(1.5);
  vision::Evidence evidence;
  Draw(body, truth, StandingOn(body, 0.0, 6.0, 1.8), &evidence);
  AthleteSetupInput input;
  input.image = cv::Size(kWidth, kHeight);
  io::CameraFile intrinsics_only = track::CameraFileOf(Intrinsics(), CameraPose());
  intrinsics_only.pose.reset();
  input.camera = intrinsics_only;
  const auto setup = AthleteSetupFrom(evidence, input);
  ASSERT_TRUE(setup.has_value());
  EXPECT_TRUE(setup->camera_estimated);
  EXPECT_DOUBLE_EQ(setup->camera_file.pose->height_m, track::kDefaultCameraHeightM);
  // A detector that does not see the body upright holds the setup back.
  const KeypointEvidence tumbling = Detected(60, 110, 120);
  EXPECT_FALSE(AthleteSetupFrom(evidence, input, &tumbling).has_value());
  const KeypointEvidence standing = Detected(40, 70, 104);
  EXPECT_TRUE(AthleteSetupFrom(evidence, input, &standing).has_value());
}

}  // namespace
}  // namespace takeoff::pipeline
