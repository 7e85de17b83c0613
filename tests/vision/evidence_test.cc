#include "takeoff/vision/evidence.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <vector>

#include "scene.h"
#include "takeoff/core/error.h"

namespace takeoff::vision {
namespace {

using testing::AddNoise;
using testing::DrawPerson;
using testing::Iou;
using testing::MakeBackground;

const cv::Size kSize(160, 120);

// A background learned from 24 noisy frames of the empty scene.
BackgroundModel LearnEmpty(const cv::Mat& scene, cv::RNG& rng) {
  BackgroundLearner learner;
  for (int i = 0; i < 24; ++i) learner.Add(AddNoise(scene, rng));
  return learner.Learn();
}

TEST(EvidenceExtractor, EmptySceneGivesNoPerson) {
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(1);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  Evidence evidence;
  for (int i = 0; i < 5; ++i) {
    extractor.Compute(AddNoise(scene, rng), &evidence);
    EXPECT_TRUE(evidence.status.no_person);
    EXPECT_FALSE(evidence.status.moving_camera);
    EXPECT_FALSE(evidence.status.lighting_change);
    EXPECT_EQ(cv::countNonZero(evidence.silhouette), 0);
  }
}

TEST(EvidenceExtractor, FindsAPersonAndFillsEveryBuffer) {
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(2);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  cv::Mat frame = scene.clone();
  const cv::Mat truth = DrawPerson(&frame, cv::Rect(60, 30, 16, 60));
  Evidence evidence;
  extractor.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_TRUE(evidence.status.ok());
  EXPECT_EQ(evidence.status.people, 1);
  EXPECT_GT(Iou(evidence.silhouette, truth), 0.9);
  // Distances: deep inside the body and far outside it.
  EXPECT_GT(evidence.distance_inside.at<float>(70, 68), 5.0f);
  EXPECT_EQ(evidence.distance_inside.at<float>(10, 10), 0.0f);
  EXPECT_NEAR(evidence.distance_outside.at<float>(70, 40), 20.0f, 1.5f);
  EXPECT_GT(evidence.foreground.at<float>(70, 68), 0.99f);
  EXPECT_LT(evidence.foreground.at<float>(10, 10), 0.5f);
  // The body is reddish: hue near 0 (or 2 pi), saturated.
  const float hue = evidence.hue.at<float>(70, 68);
  EXPECT_TRUE(hue < 0.3f || hue > 6.0f) << hue;
  EXPECT_GT(evidence.saturation.at<float>(70, 68), 0.5f);
  EXPECT_GT(evidence.gradient_magnitude.at<float>(70, 60), 0.05f);
}

TEST(EvidenceExtractor, DistancesAreExactEuclidean) {
  // Two people (one kept as the athlete) near the border, so that every case
  // of the box-restricted transform is exercised; compared with OpenCV's exact
  // transform.
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(9);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  for (int x : {0, 30, 140}) {
    cv::Mat frame = scene.clone();
    DrawPerson(&frame, cv::Rect(x, 20, 20, 70));
    Evidence evidence;
    extractor.Reset();
    extractor.Compute(AddNoise(frame, rng), &evidence);
    ASSERT_FALSE(evidence.status.no_person);
    cv::Mat inside, outside, inverse;
    cv::distanceTransform(evidence.silhouette, inside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    cv::bitwise_not(evidence.silhouette, inverse);
    cv::distanceTransform(inverse, outside, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    double worst_inside = 0, worst_outside = 0;
    cv::minMaxLoc(cv::abs(inside - evidence.distance_inside), nullptr, &worst_inside);
    cv::minMaxLoc(cv::abs(outside - evidence.distance_outside), nullptr, &worst_outside);
    EXPECT_LT(worst_inside, 1e-3) << "person at x = " << x;
    EXPECT_LT(worst_outside, 1e-3) << "person at x = " << x;
  }
}

TEST(EvidenceExtractor, CameraPanIsFlagged) {
  // A tiled room, so that a pan changes much of the picture.
  cv::Mat scene = MakeBackground(kSize);
  for (int y = 0; y < kSize.height; y += 8) {
    for (int x = (y / 8) % 2 * 8; x < kSize.width; x += 16) {
      scene(cv::Rect(x, y, 8, 8) & cv::Rect(0, 0, kSize.width, kSize.height)) *= 0.6;
    }
  }
  cv::RNG rng(3);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  const cv::Mat pan = (cv::Mat_<double>(2, 3) << 1, 0, 6, 0, 1, 0);
  cv::Mat panned;
  cv::warpAffine(scene, panned, pan, kSize, cv::INTER_LINEAR, cv::BORDER_REFLECT);
  Evidence evidence;
  extractor.Compute(AddNoise(scene, rng), &evidence);
  EXPECT_FALSE(evidence.status.moving_camera) << evidence.status.camera_shift_px;
  extractor.Compute(AddNoise(panned, rng), &evidence);
  EXPECT_TRUE(evidence.status.moving_camera);
  EXPECT_NEAR(evidence.status.camera_shift_px, 6.0f, 1.5f);
}

TEST(EvidenceExtractor, LightingChangeIsFlagged) {
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(4);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  cv::Mat brighter;
  scene.convertTo(brighter, CV_8UC3, 1.3);
  Evidence evidence;
  extractor.Compute(AddNoise(brighter, rng), &evidence);
  EXPECT_TRUE(evidence.status.lighting_change);
  EXPECT_NEAR(evidence.status.brightness_ratio, 1.3f, 0.05f);
}

TEST(EvidenceExtractor, PersonEnteringFromTheSideIsPickedUp) {
  // The background is learned from the clip itself, in which the person walks in.
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(5);
  std::vector<cv::Mat> frames, truths;
  for (int i = 0; i < 30; ++i) {
    cv::Mat frame = scene.clone();
    truths.push_back(DrawPerson(&frame, cv::Rect(-16 + 5 * i, 35, 16, 60)));
    frames.push_back(AddNoise(frame, rng));
  }
  BackgroundLearner learner;
  for (const cv::Mat& frame : frames) learner.Add(frame);
  EvidenceExtractor extractor(learner.Learn());
  Evidence evidence;
  extractor.Compute(frames[0], &evidence);
  EXPECT_TRUE(evidence.status.no_person);  // still outside the picture
  extractor.Compute(frames[2], &evidence);  // half in view
  EXPECT_FALSE(evidence.status.no_person);
  EXPECT_TRUE(evidence.status.cut_by_border);
  for (int i = 6; i < 30; ++i) {
    extractor.Compute(frames[i], &evidence);
    ASSERT_FALSE(evidence.status.no_person) << "frame " << i;
    EXPECT_FALSE(evidence.status.cut_by_border) << "frame " << i;
    EXPECT_GT(Iou(evidence.silhouette, truths[i]), 0.85) << "frame " << i;
  }
}

TEST(EvidenceExtractor, ShadowsOnTheFloorAreNotForeground) {
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(6);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  // A cast shadow: the floor darkened to 60 %, same chromaticity.
  cv::Mat frame = scene.clone();
  const cv::Rect shadow(50, 95, 60, 15);
  scene(shadow).convertTo(frame(shadow), CV_8UC3, 0.6);
  const cv::Mat truth = DrawPerson(&frame, cv::Rect(70, 40, 14, 56));
  Evidence evidence;
  extractor.Compute(AddNoise(frame, rng), &evidence);
  const cv::Mat in_shadow = evidence.silhouette(cv::Rect(50, 100, 60, 10));
  EXPECT_LT(cv::countNonZero(in_shadow), 15);  // a few mixed pixels at the feet at most
  EXPECT_GT(Iou(evidence.silhouette, truth), 0.85);
}

TEST(EvidenceExtractor, DarkClothingOfTheBackgroundsHueIsNotShadow) {
  // Shorts that are the wall darkened to 50 % pass the shadow test pixel by
  // pixel; lying between the torso and the legs (the sides of the body
  // still join them), they are athlete. (Shorts as wide as the body would
  // cut it in two: the legs then join as a piece only when near enough.)
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(11);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  cv::Mat frame = scene.clone();
  const cv::Mat truth = DrawPerson(&frame, cv::Rect(70, 20, 16, 60));
  const cv::Rect shorts(72, 45, 12, 10);
  scene(shorts).convertTo(frame(shorts), CV_8UC3, 0.5);
  Evidence evidence;
  extractor.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_GT(cv::countNonZero(evidence.silhouette(shorts)), shorts.area() * 9 / 10);
  EXPECT_GT(Iou(evidence.silhouette, truth), 0.9);
  // Without the reclaiming, the shorts are lost (the test above is not vacuous).
  EvidenceOptions options;
  options.reclaim_shadow_pieces = false;
  EvidenceExtractor plain(LearnEmpty(scene, rng), options);
  plain.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_LT(cv::countNonZero(evidence.silhouette(shorts)), shorts.area() / 2);
}

TEST(EvidenceExtractor, OutlineRefinementPeelsOnlyTheOuterRing) {
  // A seam in the second column from the body's left edge, of a colour near
  // the background's (the wall 15 levels lighter), down to the feet. It is
  // within 2 px of the outline, but not at it: athlete on both sides, so it
  // is no mixed pixel of the outline, and the refinement keeps it.
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(12);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  cv::Mat frame = scene.clone();
  const cv::Mat truth = DrawPerson(&frame, cv::Rect(70, 20, 16, 60));
  const cv::Rect seam(71, 40, 1, 40);
  scene(seam).convertTo(frame(seam), CV_8UC3, 1.0, 15.0);
  Evidence evidence;
  extractor.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_GT(cv::countNonZero(evidence.silhouette(seam)), seam.area() * 9 / 10);
  EXPECT_GT(Iou(evidence.silhouette, truth), 0.9);
  // Judging every pixel within 2 px of the outline cuts the seam out (the
  // test above is not vacuous): the core's colour is the body's.
  EvidenceOptions options;
  options.peel_outline = false;
  EvidenceExtractor every(LearnEmpty(scene, rng), options);
  every.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_LT(cv::countNonZero(evidence.silhouette(seam)), seam.area() / 2);
}

TEST(EvidenceExtractor, OutlineRefinementWeighsTheLumaOverTheSmearedChroma) {
  // A column just left of the body with the wall's luma but most (83 %) of
  // the body's chroma: what 4:2:0 video makes of the wall beside an edge.
  // In luma it is wall, so it is not athlete; by the Euclidean distance over
  // B, G, R (outline_chroma_weight 1) it is nearer the body's colour.
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(13);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  cv::Mat frame = scene.clone();
  const cv::Scalar body(40, 30, 200);
  DrawPerson(&frame, cv::Rect(70, 20, 16, 60), body);
  const cv::Rect halo(69, 36, 1, 40);
  for (int y = halo.y; y < halo.y + halo.height; ++y) {
    const cv::Vec3b wall = scene.at<cv::Vec3b>(y, halo.x);
    float d[3];
    for (int c = 0; c < 3; ++c) d[c] = static_cast<float>(body[c]) - wall[c];
    const float luma = 0.114f * d[0] + 0.587f * d[1] + 0.299f * d[2];
    cv::Vec3b& out = frame.at<cv::Vec3b>(y, halo.x);
    for (int c = 0; c < 3; ++c) out[c] = cv::saturate_cast<uint8_t>(wall[c] + 0.83f * (d[c] - luma));
  }
  Evidence evidence;
  extractor.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_LT(cv::countNonZero(evidence.silhouette(halo)), halo.area() / 5);
  EvidenceOptions options;
  options.outline_chroma_weight = 1.0f;
  EvidenceExtractor euclidean(LearnEmpty(scene, rng), options);
  euclidean.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_GT(cv::countNonZero(evidence.silhouette(halo)), halo.area() * 4 / 5);
}

// A person with two legs (torso and head by DrawPerson above them); returns
// the mask. The gap between the legs is `gap` pixels wide.
cv::Mat DrawTwoLeggedPerson(cv::Mat* frame, int x, int gap, cv::Scalar colour) {
  cv::Mat mask = DrawPerson(frame, cv::Rect(x, 20, 16, 40), colour);
  const int leg = (16 - gap) / 2;
  cv::Mat legs(frame->size(), CV_8UC1, cv::Scalar(0));
  cv::rectangle(legs, cv::Rect(x, 60, leg, 26), cv::Scalar(255), -1);
  cv::rectangle(legs, cv::Rect(x + 16 - leg, 60, leg, 26), cv::Scalar(255), -1);
  frame->setTo(colour, legs);
  return mask | legs;
}

TEST(EvidenceExtractor, ShadowColoursLearnedOverTheClipOutweighTheBorder) {
  // A cast shadow on the floor between the legs borders the athlete on most
  // of its outline, so the border rule alone takes it for dark clothing.
  // Over the frames before, the same shadow lay beside the feet (not
  // bordering the athlete): its colours are the shadows', not the athlete's.
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(21);
  const BackgroundModel background = LearnEmpty(scene, rng);
  const cv::Rect beside(80, 80, 12, 12);
  const cv::Rect between(66, 72, 4, 14);
  auto frame_with_shadow = [&](const cv::Rect& shadow) {
    cv::Mat frame = scene.clone();
    scene(shadow).convertTo(frame(shadow), CV_8UC3, 0.6);
    DrawTwoLeggedPerson(&frame, 60, 4, cv::Scalar(40, 30, 200));
    return AddNoise(frame, rng);
  };
  std::vector<cv::Mat> learning;
  for (int i = 0; i < 12; ++i) learning.push_back(frame_with_shadow(beside));
  const cv::Mat test = frame_with_shadow(between);
  auto shadow_pixels_kept = [&](bool appearance_model) {
    EvidenceOptions options;
    options.appearance_model = appearance_model;
    EvidenceExtractor extractor(background, options);
    Evidence evidence;
    for (const cv::Mat& frame : learning) extractor.Compute(frame, &evidence);
    EXPECT_LT(cv::countNonZero(evidence.silhouette(beside)), beside.area() / 10);
    extractor.Compute(test, &evidence);
    return cv::countNonZero(evidence.silhouette(between));
  };
  EXPECT_LT(shadow_pixels_kept(true), between.area() / 4);
  // The border rule alone keeps it (the test above is not vacuous).
  EXPECT_GT(shadow_pixels_kept(false), between.area() / 2);
}

TEST(EvidenceExtractor, LearnedColoursKeepDarkClothingOfTheBackgroundsHue) {
  // The dark shorts of DarkClothingOfTheBackgroundsHueIsNotShadow, frame
  // after frame, with a cast shadow beside the feet: the colour models
  // learn the shadow, and the shorts stay athlete.
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(22);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  cv::Mat frame = scene.clone();
  const cv::Rect shadow(90, 82, 14, 12);
  scene(shadow).convertTo(frame(shadow), CV_8UC3, 0.6);
  const cv::Mat truth = DrawPerson(&frame, cv::Rect(70, 20, 16, 60));
  const cv::Rect shorts(72, 45, 12, 10);
  scene(shorts).convertTo(frame(shorts), CV_8UC3, 0.5);
  Evidence evidence;
  for (int i = 0; i < 12; ++i) extractor.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_GT(cv::countNonZero(evidence.silhouette(shorts)), shorts.area() * 9 / 10);
  EXPECT_LT(cv::countNonZero(evidence.silhouette(shadow)), shadow.area() / 10);
  EXPECT_GT(Iou(evidence.silhouette, truth), 0.9);
}

TEST(EvidenceExtractor, PersonInPiecesIsOneAthlete) {
  // A torso of the wall's colour leaves head-and-shoulders and legs, each
  // below a person's size and a pixel apart; together they are the athlete.
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(12);
  cv::Mat frame = scene.clone();
  const cv::Mat upper = DrawPerson(&frame, cv::Rect(70, 20, 8, 14));
  cv::Mat lower(kSize, CV_8UC1, cv::Scalar(0));
  cv::rectangle(lower, cv::Rect(70, 35, 8, 16), cv::Scalar(255), -1);
  frame.setTo(cv::Scalar(40, 30, 200), lower);
  EvidenceOptions options;
  options.person_fraction = 0.01f;  // 192 px: each piece (< 130 px) is smaller
  EvidenceExtractor pieces(LearnEmpty(scene, rng), options);
  Evidence evidence;
  pieces.Compute(AddNoise(frame, rng), &evidence);
  ASSERT_FALSE(evidence.status.no_person);
  EXPECT_EQ(evidence.status.people, 1);
  EXPECT_GT(Iou(evidence.silhouette, upper | lower), 0.8);
}

TEST(EvidenceExtractor, FollowsTheAthleteWhenSomeoneLargerWalksIn) {
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(13);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  Evidence evidence;
  for (int i = 0; i < 12; ++i) {
    cv::Mat frame = scene.clone();
    const cv::Mat athlete = DrawPerson(&frame, cv::Rect(30, 40 - (i % 4), 8, 30));
    // From frame 4 a person ten times larger walks in from the right: the
    // athlete is then below a fifth of the largest region, which no longer
    // counts as a person, but stays the one followed.
    if (i >= 4) DrawPerson(&frame, cv::Rect(150 - 6 * (i - 4), 15, 24, 90), cv::Scalar(200, 40, 30));
    extractor.Compute(AddNoise(frame, rng), &evidence);
    ASSERT_FALSE(evidence.status.no_person) << "frame " << i;
    EXPECT_GT(Iou(evidence.silhouette, athlete), 0.8) << "frame " << i;
  }
}

TEST(EvidenceExtractor, SeveralPeopleAreReported) {
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(7);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  cv::Mat frame = scene.clone();
  DrawPerson(&frame, cv::Rect(20, 30, 16, 60));
  DrawPerson(&frame, cv::Rect(110, 35, 14, 55), cv::Scalar(200, 40, 30));
  Evidence evidence;
  extractor.Compute(AddNoise(frame, rng), &evidence);
  EXPECT_TRUE(evidence.status.several_people);
  EXPECT_EQ(evidence.status.people, 2);
  // One of them is the athlete: the silhouette lies on one side only.
  const int left = cv::countNonZero(evidence.silhouette(cv::Rect(0, 0, 80, 120)));
  const int right = cv::countNonZero(evidence.silhouette(cv::Rect(80, 0, 80, 120)));
  EXPECT_TRUE(left == 0 || right == 0);
}

TEST(EvidenceExtractor, FrameOfADifferentSizeIsAClearError) {
  EvidenceExtractor extractor(BackgroundModel::FromImage(MakeBackground({320, 240})));
  Evidence evidence;
  try {
    extractor.Compute(MakeBackground({160, 120}), &evidence);
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("160x120"), std::string::npos) << message;
    EXPECT_NE(message.find("320x240"), std::string::npos) << message;
  }
}

TEST(EvidenceExtractor, ReusesItsBuffersFrameAfterFrame) {
  const cv::Mat scene = MakeBackground(kSize);
  cv::RNG rng(8);
  EvidenceExtractor extractor(LearnEmpty(scene, rng));
  Evidence evidence;
  cv::Mat frame = scene.clone();
  DrawPerson(&frame, cv::Rect(60, 30, 16, 60));
  extractor.Compute(AddNoise(frame, rng), &evidence);
  const std::vector<const uchar*> before = {
      evidence.silhouette.data,         evidence.foreground.data,
      evidence.distance_inside.data,    evidence.distance_outside.data,
      evidence.gradient_magnitude.data, evidence.gradient_orientation.data,
      evidence.hue.data,                evidence.saturation.data,
      evidence.intensity.data};
  for (int i = 0; i < 3; ++i) extractor.Compute(AddNoise(i == 1 ? scene : frame, rng), &evidence);
  const std::vector<const uchar*> after = {
      evidence.silhouette.data,         evidence.foreground.data,
      evidence.distance_inside.data,    evidence.distance_outside.data,
      evidence.gradient_magnitude.data, evidence.gradient_orientation.data,
      evidence.hue.data,                evidence.saturation.data,
      evidence.intensity.data};
  EXPECT_EQ(before, after);
}

TEST(EvidenceOptions, CheckNamesTheField) {
  EvidenceOptions options;
  options.strong_sigmas = 1.0f;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("strong_sigmas"), std::string::npos);
  }
  EvidenceOptions weights;
  weights.outline_chroma_weight = 1.5f;
  try {
    weights.Check();
    FAIL() << "no error";
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("outline_chroma_weight"), std::string::npos);
  }
}

}  // namespace
}  // namespace takeoff::vision
