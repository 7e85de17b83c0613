// Parity of the converted MoveNet (ONNX through OpenCV DNN, decoded in C++)
// with the original TensorFlow.js graph model run by tools/movenet/reference.mjs
// (TensorFlow.js 4.22, wasm backend) on the very same input crops: real
// photographs (opencv-doc's basketball1.png, crops inside and reaching
// outside the image) and frames of a synthetic clip rendered here.
// Keypoints must agree within 0.05 px, every head value within 1e-3.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "takeoff/cue/keypoint_detector.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/synth/clip.h"

namespace takeoff::cue {

// The test's name shows the model, not its bytes.
void PrintTo(MovenetModel model, std::ostream* os) { *os << ModelName(model); }

namespace {

namespace fs = std::filesystem;

constexpr double kKeypointTolerancePx = 0.05;
constexpr double kHeadTolerance = 1e-3;
constexpr const char* kBasketball = "/usr/share/doc/opencv-doc/examples/data/basketball1.png";

struct Case {
  std::string name;
  cv::Mat bgr;
  SquareCrop crop;
};

fs::path TempDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("takeoff_movenet_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Frames 12, 30 and 45 of a small synthetic back salto, each with a crop
// around its true keypoints (the side 1.5 times the larger extent).
std::vector<Case> SyntheticCases(const fs::path& dir) {
  synth::ClipOptions options;
  options.skill = io::Skill::kBackTuckSalto;
  options.seed = 5;
  options.write_masks = false;
  synth::WriteClip(options, dir.string());
  const io::AnalysisFile truth = io::ReadAnalysisFile((dir / "truth.json").string());
  cv::VideoCapture video((dir / "clip.mp4").string());
  std::vector<Case> cases;
  cv::Mat frame;
  for (int index = 0; video.read(frame); ++index) {
    if (index != 12 && index != 30 && index != 45) continue;
    const auto& keypoints = truth.frames.at(index).keypoints_2d;
    if (!keypoints) continue;
    double lo_x = 1e9, lo_y = 1e9, hi_x = -1e9, hi_y = -1e9;
    for (const auto& uv : *keypoints) {
      lo_x = std::min(lo_x, uv.x());
      hi_x = std::max(hi_x, uv.x());
      lo_y = std::min(lo_y, uv.y());
      hi_y = std::max(hi_y, uv.y());
    }
    cases.push_back(
        {"synthetic salto frame " + std::to_string(index),
         frame.clone(),
         {0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y), 1.5 * std::max(hi_x - lo_x, hi_y - lo_y)}});
  }
  fs::remove_all(dir);
  return cases;
}

nlohmann::json RunReference(MovenetModel model, const std::vector<fs::path>& crops,
                            const fs::path& out) {
  const fs::path models = DefaultModelDir();
  std::string command = "node '" + std::string(TAKEOFF_SOURCE_DIR) +
                        "/tools/movenet/reference.mjs' --modules '" +
                        (models / "node" / "node_modules").string() + "' --model '" +
                        (models / (std::string(ModelName(model)) + ".json")).string() +
                        "' --out '" + out.string() + "'";
  for (const fs::path& crop : crops) command += " '" + crop.string() + "'";
  if (std::system(command.c_str()) != 0) {
    ADD_FAILURE() << "the TensorFlow.js reference failed (run scripts/setup_models.sh): "
                  << command;
    return {};
  }
  std::ifstream in(out);
  return nlohmann::json::parse(in);
}

double MaxHeadDifference(const cv::Mat& blob, const nlohmann::json& reference) {
  const std::vector<int> shape = reference.at("shape").get<std::vector<int>>();
  EXPECT_EQ(shape, std::vector<int>(blob.size.p, blob.size.p + blob.dims));
  const std::vector<float> data = reference.at("data").get<std::vector<float>>();
  EXPECT_EQ(data.size(), blob.total());
  if (data.size() != blob.total()) return INFINITY;
  const float* ours = blob.ptr<float>();
  double worst = 0;
  for (size_t i = 0; i < data.size(); ++i) {
    worst = std::max(worst, std::abs(static_cast<double>(ours[i]) - data[i]));
  }
  return worst;
}

class MovenetParityTest : public ::testing::TestWithParam<MovenetModel> {};

TEST_P(MovenetParityTest, AgreesWithTensorFlowJs) {
  const MovenetModel model = GetParam();
  KeypointDetector::Options options;
  options.model = model;
  KeypointDetector detector(options);  // throws, telling to run scripts/setup_models.sh

  const fs::path dir = TempDir(std::string(ModelName(model)));
  std::vector<Case> cases;
  const cv::Mat basketball = cv::imread(kBasketball, cv::IMREAD_COLOR);
  ASSERT_FALSE(basketball.empty())
      << kBasketball << " missing: install opencv-doc (scripts/setup.sh)";
  cases.push_back({"basketball, left player", basketball, {100, 280, 440}});
  cases.push_back({"basketball, right player past the edge", basketball, {540, 260, 460}});
  cases.push_back({"basketball, whole picture", basketball, {320, 240, 640}});
  static const std::vector<Case> synthetic = SyntheticCases(TempDir("clip"));  // rendered once
  cases.insert(cases.end(), synthetic.begin(), synthetic.end());
  ASSERT_EQ(cases.size(), 6u);

  std::vector<fs::path> crops;
  std::vector<cv::Mat> inputs;
  for (size_t i = 0; i < cases.size(); ++i) {
    cv::Mat rgb;
    detector.MakeInput(cases[i].bgr, cases[i].crop, &rgb);
    crops.push_back(dir / ("crop" + std::to_string(i) + ".rgb"));
    std::ofstream(crops.back(), std::ios::binary)
        .write(reinterpret_cast<const char*>(rgb.data),
               static_cast<std::streamsize>(rgb.total() * 3));
    inputs.push_back(rgb);
  }
  const nlohmann::json reference = RunReference(model, crops, dir / "reference.json");
  ASSERT_EQ(reference.size(), cases.size());

  double worst_px = 0, worst_head = 0;
  double worst_by_head[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < cases.size(); ++i) {
    SCOPED_TRACE(cases[i].name);
    const Case& c = cases[i];
    const Detection& detection = detector.DetectInput(inputs[i], c.crop);
    const nlohmann::json& ref = reference[i];
    const char* heads[] = {"heatmaps", "centre", "regression", "offsets"};
    const cv::Mat* blobs[] = {&detection.heads.heatmaps, &detection.heads.centre,
                              &detection.heads.regression, &detection.heads.offsets};
    for (int h = 0; h < 4; ++h) {
      const double difference = MaxHeadDifference(*blobs[h], ref.at(heads[h]));
      EXPECT_LE(difference, kHeadTolerance) << heads[h];
      worst_head = std::max(worst_head, difference);
      worst_by_head[h] = std::max(worst_by_head[h], difference);
    }
    const double x0 = c.crop.centre_x - 0.5 * c.crop.side;
    const double y0 = c.crop.centre_y - 0.5 * c.crop.side;
    for (int k = 0; k < kNumCocoKeypoints; ++k) {
      const auto yxs = ref.at("keypoints").at(k).get<std::vector<double>>();
      const double y = y0 + yxs[0] * c.crop.side;
      const double x = x0 + yxs[1] * c.crop.side;
      const DetectedKeypoint& ours = detection.keypoints[k];
      EXPECT_NEAR(ours.x, x, kKeypointTolerancePx) << kCocoKeypointNames[k];
      EXPECT_NEAR(ours.y, y, kKeypointTolerancePx) << kCocoKeypointNames[k];
      EXPECT_NEAR(ours.score, yxs[2], kHeadTolerance) << kCocoKeypointNames[k];
      worst_px = std::max({worst_px, std::abs(ours.x - x), std::abs(ours.y - y)});
    }
  }
  std::cout << ModelName(model) << ": " << cases.size() << " crops, largest keypoint difference "
            << worst_px << " px, largest head differences: heatmaps " << worst_by_head[0]
            << ", centre " << worst_by_head[1] << ", regression " << worst_by_head[2]
            << ", offsets " << worst_by_head[3] << "\n";
  RecordProperty("max_keypoint_difference_px", std::to_string(worst_px));
  RecordProperty("max_head_difference", std::to_string(worst_head));
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(BothModels, MovenetParityTest,
                         ::testing::Values(MovenetModel::kLightning, MovenetModel::kThunder),
                         [](const auto& info) {
                           return info.param == MovenetModel::kThunder ? "Thunder" : "Lightning";
                         });

}  // namespace
}  // namespace takeoff::cue
