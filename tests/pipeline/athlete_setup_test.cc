// The athlete's box for the stature: grown to the head and feet a detector
// sees only where the silhouette clearly misses them.

#include "takeoff/pipeline/athlete_setup.h"

#include <gtest/gtest.h>

namespace takeoff::pipeline {
namespace {

using track::CueJoint;
using track::KeypointEvidence;

// An upright body whose nose is at row `nose` and ankles at row `ankles`.
KeypointEvidence Upright(float nose, float ankles, float score = 0.9f) {
  KeypointEvidence k;
  const float x = 100;
  const float extent = ankles - nose;
  k.Add(CueJoint::kNose, {x, nose}, score);
  for (CueJoint j : {CueJoint::kLeftShoulder, CueJoint::kRightShoulder}) k.Add(j, {x, nose + 0.12f * extent}, score);
  for (CueJoint j : {CueJoint::kLeftHip, CueJoint::kRightHip}) k.Add(j, {x, nose + 0.45f * extent}, score);
  for (CueJoint j : {CueJoint::kLeftAnkle, CueJoint::kRightAnkle}) k.Add(j, {x, ankles}, score);
  return k;
}

TEST(WholeBodyBox, GrowsABoxThatMissesTheHeadToTheVertex) {
  // Nose at 60, ankles at 200: vertex about 14 px above the nose, soles 6 px below the ankles.
  const KeypointEvidence k = Upright(60, 200);
  const cv::Rect headless(80, 90, 40, 116);  // rows 90..206: the head is missing
  const cv::Rect grown = WholeBodyBox(headless, &k);
  EXPECT_NEAR(grown.y, 60 - 14, 1);
  EXPECT_EQ(grown.y + grown.height, headless.y + headless.height);  // the feet were there
  EXPECT_EQ(grown.x, headless.x);
  EXPECT_EQ(grown.width, headless.width);
  // Feet missing instead (a shadowed floor).
  const cv::Rect footless(80, 46, 40, 120);  // rows 46..166
  const cv::Rect feet = WholeBodyBox(footless, &k);
  EXPECT_EQ(feet.y, footless.y);
  EXPECT_NEAR(feet.y + feet.height, 206, 1);
}

TEST(WholeBodyBox, KeepsAWholeSilhouetteAndIgnoresUnsureOrNonUprightDetections) {
  const KeypointEvidence k = Upright(60, 200);
  // A whole silhouette a few pixels off the keypoints' estimate: kept to the pixel.
  const cv::Rect whole(80, 50, 40, 152);
  EXPECT_EQ(WholeBodyBox(whole, &k), whole);
  const cv::Rect headless(80, 90, 40, 116);
  EXPECT_EQ(WholeBodyBox(headless, nullptr), headless);
  const KeypointEvidence unsure = Upright(60, 200, 0.1f);
  EXPECT_EQ(WholeBodyBox(headless, &unsure), headless);
  const KeypointEvidence inverted = Upright(200, 60);  // a handstand: nose below the ankles
  EXPECT_EQ(WholeBodyBox(headless, &inverted), headless);
  KeypointEvidence no_nose = Upright(60, 200);
  no_nose.count[static_cast<int>(CueJoint::kNose)] = 0;
  EXPECT_EQ(WholeBodyBox(headless, &no_nose), headless);
}

}  // namespace
}  // namespace takeoff::pipeline
