#include "takeoff/cue/crop.h"

#include <gtest/gtest.h>

#include "takeoff/core/error.h"

namespace takeoff::cue {
namespace {

void Set(Detection* d, CocoKeypoint k, double x, double y, float score) {
  d->keypoints[static_cast<int>(k)] = {x, y, score};
}

// Every joint unseen (score 0.05) at the frame's centre.
Detection Unseen() {
  Detection d;
  for (DetectedKeypoint& k : d.keypoints) k = {160, 120, 0.05f};
  return d;
}

TEST(WholeFrameCrop, IsTheSquareAroundTheFrame) {
  const SquareCrop crop = WholeFrameCrop({320, 240});
  EXPECT_DOUBLE_EQ(crop.centre_x, 160);
  EXPECT_DOUBLE_EQ(crop.centre_y, 120);
  EXPECT_DOUBLE_EQ(crop.side, 320);
}

TEST(FollowingCrop, CentresOnTheHipsAndCoversTheBody) {
  Detection d = Unseen();
  Set(&d, CocoKeypoint::kLeftHip, 110, 150, 0.9f);
  Set(&d, CocoKeypoint::kRightHip, 100, 150, 0.9f);
  Set(&d, CocoKeypoint::kLeftShoulder, 110, 110, 0.9f);
  Set(&d, CocoKeypoint::kRightShoulder, 100, 110, 0.9f);
  Set(&d, CocoKeypoint::kLeftAnkle, 105, 230, 0.9f);
  const SquareCrop crop = FollowingCrop(d, {320, 240});
  EXPECT_DOUBLE_EQ(crop.centre_x, 105);
  EXPECT_DOUBLE_EQ(crop.centre_y, 150);
  EXPECT_DOUBLE_EQ(crop.side, 2 * 1.2 * 80);  // the body (ankle 80 px below) beats 1.9 x torso (40)
  // An unseen joint far away does not count.
  Set(&d, CocoKeypoint::kNose, 300, 0, 0.1f);
  EXPECT_DOUBLE_EQ(FollowingCrop(d, {320, 240}).side, 2 * 1.2 * 80);
  // A crouched body: the torso decides.
  Set(&d, CocoKeypoint::kLeftAnkle, 105, 160, 0.9f);
  EXPECT_DOUBLE_EQ(FollowingCrop(d, {320, 240}).side, 2 * 1.9 * 40);
}

TEST(FollowingCrop, FallsBackToTheWholeFrame) {
  Detection d = Unseen();
  Set(&d, CocoKeypoint::kLeftHip, 110, 150, 0.9f);  // hips without shoulders: no torso
  Set(&d, CocoKeypoint::kRightHip, 100, 150, 0.9f);
  const SquareCrop lost = FollowingCrop(d, {320, 240});
  EXPECT_DOUBLE_EQ(lost.side, 320);
  EXPECT_DOUBLE_EQ(lost.centre_x, 160);
  Set(&d, CocoKeypoint::kLeftShoulder, 110, 10, 0.9f);  // a torso too large for the frame
  Set(&d, CocoKeypoint::kRightShoulder, 100, 10, 0.9f);
  EXPECT_DOUBLE_EQ(FollowingCrop(d, {320, 240}).side, 320);
}

TEST(FollowingCrop, ChecksItsOptions) {
  FollowingCropOptions options;
  options.torso_factor = 0;
  EXPECT_THROW(FollowingCrop(Unseen(), {320, 240}, options), InvalidOptions);
}

}  // namespace
}  // namespace takeoff::cue
