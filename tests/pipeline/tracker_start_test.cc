// The tracker start-up `takeoff analyze` and `takeoff live` share.

#include "takeoff/pipeline/tracker_start.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "takeoff/body/anthropometry.h"
#include "takeoff/track/frame_record.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::pipeline {
namespace {

// A 320x240 frame whose silhouette is an upright body-sized figure: head,
// trunk and legs, 150 px tall, its feet on row 210.
vision::Evidence UprightFigure() {
  cv::Mat mask(240, 320, CV_8UC1, cv::Scalar(0));
  cv::circle(mask, {160, 72}, 10, cv::Scalar(255), cv::FILLED);                  // head
  cv::rectangle(mask, cv::Rect(146, 82, 28, 60), cv::Scalar(255), cv::FILLED);   // trunk
  cv::rectangle(mask, cv::Rect(147, 142, 11, 68), cv::Scalar(255), cv::FILLED);  // legs
  cv::rectangle(mask, cv::Rect(162, 142, 11, 68), cv::Scalar(255), cv::FILLED);
  vision::Evidence evidence;
  vision::ReplaceSilhouette(mask, &evidence);
  return evidence;
}

std::optional<AthleteSetup> SetupOf(const vision::Evidence& evidence) {
  AthleteSetupInput input;
  input.stature_m = 1.7;
  input.image = evidence.silhouette.size();
  return AthleteSetupFrom(evidence, input);
}

TEST(StartTracker, BuildsTheTrackerForTheSetupsAthleteAndCamera) {
  const vision::Evidence evidence = UprightFigure();
  const std::optional<AthleteSetup> setup = SetupOf(evidence);
  ASSERT_TRUE(setup.has_value()) << "the figure is no athlete to the setup";
  const StartedTracker started = StartTracker(*setup, evidence, 30.0, track::TrackerOptions{});
  ASSERT_NE(started.skeleton, nullptr);
  ASSERT_NE(started.masses, nullptr);
  ASSERT_NE(started.scorer, nullptr);
  ASSERT_NE(started.tracker, nullptr);
  // The fitted scale is one of the candidates tried.
  bool candidate = false;
  for (double s : {0.9, 1.0, 1.1, 1.2, 1.35}) candidate = candidate || started.radius_scale == s;
  EXPECT_TRUE(candidate) << "radius_scale " << started.radius_scale;
  // The camera is the setup's: a point projects to the same pixel.
  const Eigen::Vector3d point(0.1, 0.2, 1.0);
  const auto a = started.camera.Project(point);
  const auto b = setup->camera.Project(point);
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_EQ(*a, *b);
  }
}

TEST(StartedTracker, RecordOfAFrameWithoutPoseCarriesNoPoseFields) {
  const StartedTracker empty;  // never started: a frame before the athlete was found
  track::TrackedFrame t;
  t.frame = 45;
  t.status = io::FrameStatus::kLost;
  t.confidence = 0.25;
  const io::FrameRecord r = empty.Record(t, 30.0);
  EXPECT_EQ(r.frame, 45);
  EXPECT_DOUBLE_EQ(r.time_s, 1.5);
  EXPECT_EQ(r.status, io::FrameStatus::kLost);
  EXPECT_EQ(r.confidence, 0.25);
  EXPECT_FALSE(r.keypoints_3d.has_value());
  EXPECT_FALSE(r.keypoints_2d.has_value());
  EXPECT_FALSE(r.com.has_value());
}

TEST(StartedTracker, RecordOfAPoseIsTheForwardKinematicsOfIt) {
  const vision::Evidence evidence = UprightFigure();
  const std::optional<AthleteSetup> setup = SetupOf(evidence);
  ASSERT_TRUE(setup.has_value());
  const StartedTracker started = StartTracker(*setup, evidence, 60.0, track::TrackerOptions{});
  track::TrackedFrame t;
  t.frame = 12;
  t.status = io::FrameStatus::kTracked;
  t.confidence = 0.8;
  t.pose = Pose{};
  t.pose->root_position = Eigen::Vector3d(0.3, -0.2, 0.95);
  const io::FrameRecord r = started.Record(t, 60.0);
  io::FrameRecord expected;
  expected.frame = 12;
  expected.time_s = 0.2;
  expected.status = io::FrameStatus::kTracked;
  expected.confidence = 0.8;
  track::FillPoseFields(*started.skeleton, *started.masses, setup->camera, *t.pose, &expected);
  ASSERT_TRUE(r.keypoints_3d.has_value());
  EXPECT_EQ(r, expected);
}

TEST(PosesFileHeader, CarriesTheVideoCameraAndAthlete) {
  AthleteSetup setup;
  setup.athlete = Athlete::Default(Sex::kMale);
  setup.athlete.stature = 1.82;
  setup.athlete.mass = 77.0;
  setup.camera_file.fx = 400;
  const io::AnalysisFile file = PosesFileHeader("/some/dir/run.mp4", 60.0, 640, 480, 185, setup);
  EXPECT_EQ(file.video.path, "run.mp4");
  EXPECT_EQ(file.video.fps, 60.0);
  EXPECT_EQ(file.video.width, 640);
  EXPECT_EQ(file.video.height, 480);
  EXPECT_EQ(file.video.frames, 185);
  EXPECT_EQ(file.camera.fx, 400);
  EXPECT_EQ(file.athlete.height_m, 1.82);
  EXPECT_EQ(file.athlete.mass_kg, 77.0);
  EXPECT_EQ(file.athlete.sex, io::Sex::kMale);
  EXPECT_TRUE(file.frames.empty());
}

}  // namespace
}  // namespace takeoff::pipeline
