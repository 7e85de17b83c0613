#include "takeoff/cue/keypoint_detector.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "takeoff/core/error.h"

namespace takeoff::cue {
namespace {

namespace fs = std::filesystem;

constexpr const char* kBasketball = "/usr/share/doc/opencv-doc/examples/data/basketball1.png";

KeypointDetector::Options ModelOptions(MovenetModel model) {
  KeypointDetector::Options options;
  options.model = model;
  return options;
}

cv::Mat Blob(int channels, int cells) {
  const int shape[] = {1, channels, cells, cells};
  return cv::Mat(4, shape, CV_32F, cv::Scalar(0));
}

float& At(cv::Mat& blob, int c, int row, int col) {
  return blob.ptr<float>(0, c)[row * blob.size[3] + col];
}

TEST(CocoKeypoints, MapOnlyWhereTheAnatomyCorresponds) {
  EXPECT_EQ(ToKeypoint(CocoKeypoint::kLeftKnee), Keypoint::kLeftKnee);
  EXPECT_EQ(ToKeypoint(CocoKeypoint::kRightWrist), Keypoint::kRightWrist);
  EXPECT_EQ(ToKeypoint(CocoKeypoint::kLeftHip), Keypoint::kLeftHip);
  EXPECT_FALSE(ToKeypoint(CocoKeypoint::kNose).has_value());
  EXPECT_FALSE(ToKeypoint(CocoKeypoint::kRightEar).has_value());
  EXPECT_FALSE(ToCocoKeypoint(Keypoint::kPelvis).has_value());
  EXPECT_FALSE(ToCocoKeypoint(Keypoint::kLeftToe).has_value());
  int mapped = 0;
  for (int c = 0; c < kNumCocoKeypoints; ++c) {
    const auto ours = ToKeypoint(static_cast<CocoKeypoint>(c));
    if (!ours) continue;
    ++mapped;
    EXPECT_EQ(ToCocoKeypoint(*ours), static_cast<CocoKeypoint>(c));
    // The names agree: "left_knee" and "l_knee".
    const std::string coco(kCocoKeypointNames[c]);
    const std::string name(kKeypointNames[static_cast<int>(*ours)]);
    EXPECT_EQ(coco.substr(0, 1), name.substr(0, 1));
    EXPECT_EQ(coco.substr(coco.find('_')), name.substr(name.find('_'))) << coco;
  }
  EXPECT_EQ(mapped, 12);
}

TEST(KeypointDetector, MissingModelsSayHowToGetThem) {
  KeypointDetector::Options options;
  options.model_dir = "/nonexistent/takeoff-models";
  try {
    KeypointDetector detector(options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scripts/setup_models.sh"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("movenet-lightning.onnx"), std::string::npos) << e.what();
  }
}

TEST(KeypointDetector, ModelFilesMatchTheirRecordedHashes) {
  const std::string command = "cd '" + DefaultModelDir().string() +
                              "' && sha256sum --check --quiet '" TAKEOFF_SOURCE_DIR
                              "/tools/movenet/models.sha256'";
  EXPECT_EQ(std::system(command.c_str()), 0)
      << "the models in " << DefaultModelDir() << " are missing or differ from "
      << "tools/movenet/models.sha256: run scripts/setup_models.sh";
}

TEST(KeypointDetector, ConvertingAgainGivesTheSameBytes) {
  const fs::path dir =
      fs::temp_directory_path() / ("takeoff_movenet_convert_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string command =
      "/usr/bin/python3 '" TAKEOFF_SOURCE_DIR "/tools/movenet/tfjs_to_onnx.py' '" +
      (DefaultModelDir() / "movenet-lightning.json").string() + "' '" +
      (dir / "movenet-lightning.onnx").string() + "' && cd '" + dir.string() +
      "' && grep -E ' movenet-lightning\\.(onnx|decode\\.json)$' '" TAKEOFF_SOURCE_DIR
      "/tools/movenet/models.sha256' | sha256sum --check --quiet";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  fs::remove_all(dir);
}

TEST(KeypointDetector, InputSizesAreMoveNets) {
  KeypointDetector lightning(ModelOptions(MovenetModel::kLightning));
  EXPECT_EQ(lightning.input_size(), 192);
  EXPECT_EQ(lightning.heatmap_size(), 48);
  KeypointDetector thunder(ModelOptions(MovenetModel::kThunder));
  EXPECT_EQ(thunder.input_size(), 256);
  EXPECT_EQ(thunder.heatmap_size(), 64);
}

TEST(KeypointDetector, RejectsBadFramesAndCrops) {
  KeypointDetector detector(ModelOptions(MovenetModel::kLightning));
  const cv::Mat frame(120, 160, CV_8UC3, cv::Scalar::all(90));
  EXPECT_THROW(detector.Detect(cv::Mat(), {80, 60, 100}), InputError);
  EXPECT_THROW(detector.Detect(cv::Mat(120, 160, CV_8UC1), {80, 60, 100}), InputError);
  EXPECT_THROW(detector.Detect(frame, {80, 60, 0}), InputError);
  EXPECT_THROW(detector.Detect(frame, {NAN, 60, 100}), InputError);
  EXPECT_THROW(detector.DetectInput(cv::Mat(100, 100, CV_8UC3), {80, 60, 100}), InputError);
}

TEST(KeypointDetector, CropsResampleTheFrameAndPadWithBlack) {
  KeypointDetector detector(ModelOptions(MovenetModel::kLightning));
  cv::Mat frame(192, 192, CV_8UC3);
  cv::randu(frame, 0, 256);
  cv::Mat rgb;
  // The frame itself, S x S: the same pixels, channels reversed.
  detector.MakeInput(frame, {96, 96, 192}, &rgb);
  ASSERT_EQ(rgb.size(), cv::Size(192, 192));
  ASSERT_EQ(rgb.type(), CV_8UC3);
  cv::Mat bgr_again;
  cv::cvtColor(rgb, bgr_again, cv::COLOR_RGB2BGR);
  EXPECT_EQ(cv::norm(bgr_again, frame, cv::NORM_INF), 0.0);
  // Shifted by half the side: the left half black, the right half the frame's left half.
  detector.MakeInput(frame, {0, 96, 192}, &rgb);
  EXPECT_EQ(rgb.at<cv::Vec3b>(50, 20), cv::Vec3b(0, 0, 0));
  const cv::Vec3b p = frame.at<cv::Vec3b>(50, 30);
  EXPECT_EQ(rgb.at<cv::Vec3b>(50, 96 + 30), cv::Vec3b(p[2], p[1], p[0]));
  // Twice as large: each crop pixel is the mean of a 2 x 2 block (bilinear at its centre).
  cv::Mat big(384, 384, CV_8UC3, cv::Scalar(10, 20, 30));
  big(cv::Rect(200, 100, 2, 2)).setTo(cv::Scalar(110, 120, 130));
  detector.MakeInput(big, {192, 192, 384}, &rgb);
  EXPECT_EQ(rgb.at<cv::Vec3b>(50, 100), cv::Vec3b(130, 120, 110));
  EXPECT_EQ(rgb.at<cv::Vec3b>(50, 101), cv::Vec3b(30, 20, 10));
  // Entirely outside the frame: black.
  detector.MakeInput(frame, {-500, -500, 100}, &rgb);
  EXPECT_EQ(cv::countNonZero(rgb.reshape(1)), 0);
}

TEST(KeypointDetector, CellsAndImagePointsConvertBothWays) {
  KeypointDetector detector(ModelOptions(MovenetModel::kLightning));
  const SquareCrop crop{140.5, 97.25, 180};
  // The crop's corners are cells 0 and H (MoveNet's normalised 0 and about 1).
  const cv::Point2d corner = detector.CellToImage(crop, 0, 0);
  EXPECT_DOUBLE_EQ(corner.x, 140.5 - 90);
  EXPECT_DOUBLE_EQ(corner.y, 97.25 - 90);
  const cv::Point2d far = detector.CellToImage(crop, 48, 48);
  EXPECT_NEAR(far.x, 140.5 + 90, 180 * 1e-3);  // the scale is float16's 1/48
  const cv::Point2d cell = detector.ImageToCell(crop, detector.CellToImage(crop, 17.3, 30.9));
  EXPECT_NEAR(cell.x, 30.9, 1e-9);
  EXPECT_NEAR(cell.y, 17.3, 1e-9);
}

// Hand-made heads: the decoding must pick the centre near the crop's centre
// over a stronger one in the corner, and each joint's peak near the regressed
// position over a stronger one far away, then add the offsets.
TEST(KeypointDetector, DecodesAsMoveNet) {
  KeypointDetector detector(ModelOptions(MovenetModel::kLightning));
  const int cells = detector.heatmap_size();
  Heads heads;
  heads.heatmaps = Blob(kNumCocoKeypoints, cells);
  heads.centre = Blob(1, cells);
  heads.regression = Blob(2 * kNumCocoKeypoints, cells);
  heads.offsets = Blob(2 * kNumCocoKeypoints, cells);
  At(heads.centre, 0, 1, 1) = 0.95f;   // strong, but far from the crop's centre
  At(heads.centre, 0, 20, 26) = 0.6f;  // the person
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    const int row = 8 + 2 * k;
    const int col = 15 + k;
    At(heads.regression, 2 * k, 20, 26) = static_cast<float>(row - 20) + 0.4f;
    At(heads.regression, 2 * k + 1, 20, 26) = static_cast<float>(col - 26) - 0.3f;
    At(heads.heatmaps, k, row, col) = 0.5f;
    At(heads.heatmaps, k, 47 - row / 2, 47) = 0.7f;  // stronger, far from the regressed place
    At(heads.offsets, 2 * k, row, col) = 0.25f;
    At(heads.offsets, 2 * k + 1, row, col) = -0.375f;
  }
  const SquareCrop crop{200, 150, 240};
  Detection detection;
  detector.Decode(heads, crop, &detection);
  EXPECT_EQ(detection.centre_row, 20);
  EXPECT_EQ(detection.centre_col, 26);
  EXPECT_FLOAT_EQ(detection.centre_score, 0.6f);
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    const double row = 8 + 2 * k + 0.25, col = 15 + k - 0.375;
    const cv::Point2d expected = detector.CellToImage(crop, row, col);
    EXPECT_NEAR(detection.keypoints[k].x, expected.x, 1e-4) << k;
    EXPECT_NEAR(detection.keypoints[k].y, expected.y, 1e-4) << k;
    EXPECT_NEAR(detection.keypoints[k].x, 200 - 120 + col / cells * 240, 0.05) << k;
    EXPECT_FLOAT_EQ(detection.keypoints[k].score, 0.5f) << k;
  }
  EXPECT_FLOAT_EQ(detection.mean_score, 0.5f);
}

TEST(KeypointDetector, HeatmapAtInterpolatesBetweenCells) {
  KeypointDetector detector(ModelOptions(MovenetModel::kLightning));
  Detection d;
  d.crop = {100, 100, 192};
  d.heads.heatmaps = Blob(kNumCocoKeypoints, detector.heatmap_size());
  At(d.heads.heatmaps, 3, 10, 20) = 0.8f;
  At(d.heads.heatmaps, 3, 10, 21) = 0.4f;
  const auto at = [&](double row, double col) {
    return detector.HeatmapAt(d, CocoKeypoint::kLeftEar, detector.CellToImage(d.crop, row, col));
  };
  EXPECT_NEAR(at(10, 20), 0.8f, 1e-5);
  EXPECT_NEAR(at(10, 20.5), 0.6f, 1e-5);
  EXPECT_NEAR(at(10.5, 20), 0.4f, 1e-5);
  EXPECT_NEAR(at(30, 30), 0.0f, 1e-9);
  EXPECT_EQ(detector.HeatmapAt(d, CocoKeypoint::kLeftEar, {-500, 100}), 0.0f);
  EXPECT_EQ(detector.HeatmapAt(d, CocoKeypoint::kNose, detector.CellToImage(d.crop, 10, 20)), 0.0f);
}

TEST(KeypointDetector, FindsThePersonInAPhotograph) {
  const cv::Mat photo = cv::imread(kBasketball, cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty()) << kBasketball << " missing: install opencv-doc (scripts/setup.sh)";
  for (MovenetModel model : {MovenetModel::kLightning, MovenetModel::kThunder}) {
    SCOPED_TRACE(std::string(ModelName(model)));
    KeypointDetector detector(ModelOptions(model));
    const Detection& d = detector.Detect(photo, {100, 280, 440});  // the player on the left
    EXPECT_GT(d.mean_score, 0.3f);
    EXPECT_GT(d.centre_score, 0.3f);
    const auto at = [&](CocoKeypoint k) { return d.keypoints[static_cast<int>(k)]; };
    // He stands upright, facing the camera, in x 35..160, y 80..480.
    for (const DetectedKeypoint& k : d.keypoints) {
      EXPECT_GT(k.x, 20);
      EXPECT_LT(k.x, 180);
      EXPECT_GT(k.y, 70);
      EXPECT_LT(k.y, 480);
    }
    EXPECT_LT(at(CocoKeypoint::kNose).y, at(CocoKeypoint::kLeftShoulder).y);
    EXPECT_LT(at(CocoKeypoint::kLeftShoulder).y, at(CocoKeypoint::kLeftHip).y);
    EXPECT_LT(at(CocoKeypoint::kLeftHip).y, at(CocoKeypoint::kLeftKnee).y);
    EXPECT_LT(at(CocoKeypoint::kLeftKnee).y, at(CocoKeypoint::kLeftAnkle).y);
    EXPECT_LT(at(CocoKeypoint::kRightKnee).y, at(CocoKeypoint::kRightAnkle).y);
    EXPECT_GT(at(CocoKeypoint::kLeftAnkle).y, 420);
    // Facing the camera: his left side is on the picture's right.
    EXPECT_GT(at(CocoKeypoint::kLeftHip).x, at(CocoKeypoint::kRightHip).x);
  }
}

TEST(KeypointDetector, AnEmptySceneGivesLowConfidence) {
  const cv::Mat photo = cv::imread(kBasketball, cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty());
  KeypointDetector detector(ModelOptions(MovenetModel::kLightning));
  const float person = detector.Detect(photo, {100, 280, 440}).mean_score;
  // The bare wall between the two players, and a uniform grey frame.
  const Detection& wall = detector.Detect(photo, {300, 200, 150});
  EXPECT_LT(wall.mean_score, 0.2f);
  EXPECT_LT(wall.mean_score, 0.5f * person);
  EXPECT_LT(wall.centre_score, 0.2f);
  const cv::Mat grey(240, 320, CV_8UC3, cv::Scalar::all(128));
  const Detection& empty = detector.Detect(grey, {160, 120, 240});
  EXPECT_LT(empty.mean_score, 0.2f);
  EXPECT_LT(empty.centre_score, 0.2f);
}

TEST(KeypointDetector, ReusesItsBuffersAndRepeatsItself) {
  const cv::Mat photo = cv::imread(kBasketball, cv::IMREAD_COLOR);
  ASSERT_FALSE(photo.empty());
  KeypointDetector detector(ModelOptions(MovenetModel::kLightning));
  const Detection first = detector.Detect(photo, {540, 260, 460});
  const cv::Mat first_heatmaps = first.heads.heatmaps.clone();
  const void* buffer = first.heads.heatmaps.data;
  detector.Detect(photo, {100, 280, 440});
  const Detection& again = detector.Detect(photo, {540, 260, 460});
  EXPECT_EQ(again.heads.heatmaps.data, buffer);
  EXPECT_EQ(cv::norm(again.heads.heatmaps, first_heatmaps, cv::NORM_INF), 0.0);
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    EXPECT_EQ(again.keypoints[k].x, first.keypoints[k].x);
    EXPECT_EQ(again.keypoints[k].y, first.keypoints[k].y);
  }
}

}  // namespace
}  // namespace takeoff::cue
