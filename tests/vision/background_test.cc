#include "takeoff/vision/background.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "scene.h"
#include "takeoff/core/error.h"

namespace takeoff::vision {
namespace {

using testing::AddNoise;
using testing::DrawPerson;
using testing::MakeBackground;

// Largest |learned - true| over the pixels of `region`.
double MaxError(const BackgroundModel& model, const cv::Mat& truth, const cv::Rect& region) {
  cv::Mat truth_f, diff;
  truth.convertTo(truth_f, CV_32FC3);
  cv::absdiff(model.mean()(region), truth_f(region), diff);
  double max_value = 0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max_value);
  return max_value;
}

TEST(BackgroundLearner, RecoversAStaticSceneUnderNoise) {
  const cv::Mat scene = MakeBackground({160, 120});
  cv::RNG rng(2);
  BackgroundLearner learner;
  for (int i = 0; i < 30; ++i) learner.Add(AddNoise(scene, rng));
  BackgroundSummary summary;
  const BackgroundModel model = learner.Learn(&summary);
  EXPECT_LT(MaxError(model, scene, cv::Rect(0, 0, 160, 120)), 6.0);
  EXPECT_GT(summary.stable_fraction, 0.95);
  EXPECT_NEAR(summary.noise_sigma, 2.0, 1.0);
}

TEST(BackgroundLearner, SeesThroughAnAthleteWhoStandsStillMostOfTheClip) {
  // The athlete stands at one spot in 70 % of the frames, then walks away:
  // the temporal median there is the athlete, the learner must not be.
  const cv::Mat scene = MakeBackground({160, 120});
  cv::RNG rng(3);
  BackgroundLearner learner;
  const cv::Rect spot(70, 40, 14, 50);
  for (int i = 0; i < 40; ++i) {
    cv::Mat frame = scene.clone();
    const int x = i < 28 ? spot.x : spot.x + 6 * (i - 27);
    if (x + spot.width < 160) DrawPerson(&frame, cv::Rect(x, spot.y, spot.width, spot.height));
    learner.Add(AddNoise(frame, rng));
  }
  const BackgroundModel model = learner.Learn();
  // Pixels of the spot off by more than 20 levels (a few at the outline at most).
  cv::Mat truth_f, diff;
  scene.convertTo(truth_f, CV_32FC3);
  cv::absdiff(model.mean()(spot), truth_f(spot), diff);
  cv::Mat worst;
  cv::cvtColor(diff, worst, cv::COLOR_BGR2GRAY);
  EXPECT_LT(cv::countNonZero(worst > 12.0), spot.area() / 20);
}

TEST(BackgroundLearner, DoesNotLearnStillLegsOfAFrontViewJump) {
  // A front view: the legs never move sideways; the torso above them
  // changes (arms, stripes), and in a few frames the athlete is in the air,
  // so that the lower legs uncover the wall. The upper legs are covered in
  // every frame and stable, and so are the pixels beside them: stable and
  // joined to the border, the legs were once learned as background.
  const cv::Mat scene = MakeBackground({160, 120});
  cv::RNG rng(5);
  BackgroundLearner learner;
  const cv::Rect legs(70, 50, 16, 36), lifted(70, 40, 16, 36);
  for (int i = 0; i < 40; ++i) {  // fewer than max_samples: every frame is kept
    cv::Mat frame = scene.clone();
    const bool flight = i % 8 == 3;  // 1 frame in 8 in the air, lifted by 10 px
    const cv::Rect at = flight ? lifted : legs;
    frame(at).setTo(cv::Scalar(140, 60, 150));
    // The torso: stripes that move from frame to frame.
    const cv::Rect torso(at.x - 4, at.y - 24, at.width + 8, 24);
    frame(torso).setTo(cv::Scalar(30, 140, 200));
    for (int y = torso.y + (i % 6); y < torso.y + torso.height; y += 6) {
      frame(cv::Rect(torso.x, y, torso.width, 2)).setTo(cv::Scalar(160, 40, 20));
    }
    learner.Add(AddNoise(frame, rng));
  }
  const BackgroundModel model = learner.Learn();
  // The lower legs (uncovered in flight) are the wall; the upper legs (never
  // uncovered) are filled from the wall, not the trousers' colour.
  const cv::Rect uncovered(legs.x, lifted.br().y, legs.width, legs.br().y - lifted.br().y);
  cv::Mat truth_f, diff, worst;
  scene.convertTo(truth_f, CV_32FC3);
  cv::absdiff(model.mean()(uncovered), truth_f(uncovered), diff);
  cv::cvtColor(diff, worst, cv::COLOR_BGR2GRAY);
  EXPECT_LT(cv::countNonZero(worst > 12.0), uncovered.area() / 20);
  const cv::Rect never(legs.x, legs.y, legs.width, lifted.br().y - legs.y);
  const cv::Scalar learned = cv::mean(model.mean()(never));
  const cv::Scalar wall = cv::mean(truth_f(never));
  const cv::Scalar trousers(140, 60, 150);
  EXPECT_LT(cv::norm(learned - wall), cv::norm(learned - trousers));
}

TEST(BackgroundLearner, KeepsEvenlySpacedSamplesOfALongClip) {
  BackgroundLearner::Options options;
  options.max_samples = 8;
  BackgroundLearner learner(options);
  const cv::Mat frame(10, 10, CV_8UC3, cv::Scalar::all(7));
  for (int i = 0; i < 1000; ++i) learner.Add(frame);
  EXPECT_GE(learner.samples(), options.max_samples / 2);
  EXPECT_LT(learner.samples(), options.max_samples);
}

TEST(BackgroundLearner, RejectsFramesOfAnotherSize) {
  BackgroundLearner learner;
  learner.Add(cv::Mat(120, 160, CV_8UC3, cv::Scalar::all(0)));
  try {
    learner.Add(cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0)));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("160x120"), std::string::npos) << e.what();
  }
}

TEST(BackgroundLearner, NothingToLearnFromIsAnError) {
  BackgroundLearner learner;
  EXPECT_THROW(learner.Learn(), InputError);
}

TEST(BackgroundLearner, SecondPassLeavesACleanBackgroundAndSaysWhatItChanged) {
  // A person walks across a static scene: the first pass gets the
  // background right, and the second (each pixel's median over the samples
  // the person found with it leaves free) must not spoil it; what it
  // changed is reported, and nothing without it.
  const cv::Mat scene = MakeBackground({160, 120});
  auto learn = [&](int second_passes, BackgroundSummary* summary) {
    cv::RNG rng(7);
    BackgroundLearner::Options options;
    options.second_passes = second_passes;
    BackgroundLearner learner(options);
    for (int i = 0; i < 40; ++i) {
      cv::Mat frame = scene.clone();
      DrawPerson(&frame, cv::Rect(20 + 3 * i, 40, 14, 50));
      learner.Add(AddNoise(frame, rng));
    }
    return learner.Learn(summary);
  };
  BackgroundSummary with, without;
  const BackgroundModel relearned = learn(2, &with);
  const BackgroundModel first = learn(0, &without);
  const cv::Rect path(20, 40, 134, 50);
  EXPECT_LT(MaxError(relearned, scene, path), 12.0);
  EXPECT_LE(MaxError(relearned, scene, path), MaxError(first, scene, path) + 1.0);
  EXPECT_EQ(without.relearned_fraction, 0.0);
  EXPECT_LT(with.relearned_fraction, 0.01);
}

TEST(BackgroundLearnerOptions, CheckNamesTheField) {
  BackgroundLearner::Options options;
  options.max_samples = 1;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("max_samples"), std::string::npos);
  }
  options = BackgroundLearner::Options();
  options.second_pass_share = 0.0f;
  try {
    options.Check();
    FAIL() << "no error";
  } catch (const InvalidOptions& e) {
    EXPECT_NE(std::string(e.what()).find("second_pass_share"), std::string::npos);
  }
}

TEST(BackgroundModel, UpdateLearnsOnlyWhereThereIsNoPerson) {
  BackgroundModel model = BackgroundModel::FromImage(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(100)));
  cv::Mat mask(4, 4, CV_8UC1, cv::Scalar(0));
  mask.at<uint8_t>(0, 0) = 255;
  for (int i = 0; i < 200; ++i) {
    model.Update(cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(120)), mask, 0.05f);
  }
  EXPECT_NEAR(model.mean().at<cv::Vec3f>(0, 0)[0], 100.0f, 1e-3);
  EXPECT_NEAR(model.mean().at<cv::Vec3f>(3, 3)[0], 120.0f, 0.1);
}

}  // namespace
}  // namespace takeoff::vision
