#include "takeoff/cue/keypoint_detector.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/dnn.hpp>
#include <sstream>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff::cue {
namespace {

// Largest input side the crop code supports (MoveNet's are 192 and 256).
constexpr int kMaxInputSize = 1024;

constexpr std::array<std::string_view, 4> kHeadNames = {"heatmaps", "centre", "regression",
                                                        "offsets"};

std::string SetupHint() { return "run scripts/setup_models.sh"; }

// Our keypoint for each COCO keypoint, -1 where none corresponds.
constexpr std::array<int, kNumCocoKeypoints> kCocoToOurs = {
    -1,
    -1,
    -1,
    -1,
    -1,
    static_cast<int>(Keypoint::kLeftShoulder),
    static_cast<int>(Keypoint::kRightShoulder),
    static_cast<int>(Keypoint::kLeftElbow),
    static_cast<int>(Keypoint::kRightElbow),
    static_cast<int>(Keypoint::kLeftWrist),
    static_cast<int>(Keypoint::kRightWrist),
    static_cast<int>(Keypoint::kLeftHip),
    static_cast<int>(Keypoint::kRightHip),
    static_cast<int>(Keypoint::kLeftKnee),
    static_cast<int>(Keypoint::kRightKnee),
    static_cast<int>(Keypoint::kLeftAnkle),
    static_cast<int>(Keypoint::kRightAnkle),
};

void CheckBlob(const cv::Mat& blob, int channels, int cells, std::string_view name) {
  if (blob.dims != 4 || blob.type() != CV_32F || blob.size[0] != 1 || blob.size[1] != channels ||
      blob.size[2] != cells || blob.size[3] != cells || !blob.isContinuous()) {
    throw LogicError("movenet head " + std::string(name) + " has an unexpected shape");
  }
}

}  // namespace

const std::array<std::string_view, kNumCocoKeypoints> kCocoKeypointNames = {
    "nose",           "left_eye",   "right_eye",   "left_ear",   "right_ear",   "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
    "right_hip",      "left_knee",  "right_knee",  "left_ankle", "right_ankle"};

std::optional<Keypoint> ToKeypoint(CocoKeypoint coco) {
  const int ours = kCocoToOurs[static_cast<int>(coco)];
  if (ours < 0) return std::nullopt;
  return static_cast<Keypoint>(ours);
}

std::optional<CocoKeypoint> ToCocoKeypoint(Keypoint keypoint) {
  for (int c = 0; c < kNumCocoKeypoints; ++c) {
    if (kCocoToOurs[c] == static_cast<int>(keypoint)) return static_cast<CocoKeypoint>(c);
  }
  return std::nullopt;
}

std::string_view ModelName(MovenetModel model) {
  return model == MovenetModel::kThunder ? "movenet-thunder" : "movenet-lightning";
}

std::filesystem::path DefaultModelDir() {
  if (const char* dir = std::getenv("TAKEOFF_MODEL_DIR"); dir != nullptr && *dir != '\0') {
    return dir;
  }
  return TAKEOFF_DEFAULT_MODEL_DIR;
}

struct KeypointDetector::Network {
  cv::dnn::Net net;
  std::vector<cv::String> output_names;
};

void KeypointDetector::Options::Check() const {}

KeypointDetector::KeypointDetector(const Options& options) : options_(options) {
  options_.Check();
  const std::filesystem::path dir =
      options_.model_dir.empty() ? DefaultModelDir() : options_.model_dir;
  const std::string stem(ModelName(options_.model));
  const std::filesystem::path onnx_path = dir / (stem + ".onnx");
  const std::filesystem::path decode_path = dir / (stem + ".decode.json");
  for (const auto& path : {onnx_path, decode_path}) {
    if (!std::filesystem::is_regular_file(path)) {
      throw InputError("keypoint detector: " + path.string() + " not found: " + SetupHint());
    }
  }

  // The decoder's constants, as the converter read them from the graph.
  nlohmann::json decode;
  try {
    std::ifstream in(decode_path);
    decode = nlohmann::json::parse(in);
    if (decode.at("format").get<std::string>() != "takeoff-movenet-decode/1") {
      throw InputError("keypoint detector: " + decode_path.string() + ": unknown format");
    }
    input_size_ = decode.at("input_size").get<int>();
    heatmap_size_ = decode.at("heatmap_size").get<int>();
    distance_offset_ = decode.at("distance_offset").get<float>();
    const auto scale = decode.at("coordinate_scale").get<std::vector<float>>();
    centre_weight_ = decode.at("centre_weight").get<std::vector<float>>();
    if (decode.at("keypoints").get<int>() != kNumCocoKeypoints || scale.size() != 2 ||
        input_size_ <= 0 || input_size_ > kMaxInputSize || heatmap_size_ * 4 != input_size_ ||
        centre_weight_.size() != static_cast<size_t>(heatmap_size_) * heatmap_size_) {
      throw InputError("keypoint detector: " + decode_path.string() + ": inconsistent sizes");
    }
    scale_y_ = scale[0];
    scale_x_ = scale[1];
  } catch (const nlohmann::json::exception& e) {
    throw InputError("keypoint detector: " + decode_path.string() + ": " + e.what() + "; " +
                     SetupHint());
  }

  network_ = std::make_unique<Network>();
  try {
    network_->net = cv::dnn::readNetFromONNX(onnx_path.string());
  } catch (const cv::Exception& e) {
    throw InputError("keypoint detector: " + onnx_path.string() + " is not a model OpenCV reads (" +
                     e.err + "); " + SetupHint());
  }
  if (network_->net.empty()) {
    throw InputError("keypoint detector: " + onnx_path.string() + " is empty; " + SetupHint());
  }
  network_->net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  network_->net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  for (const auto name : kHeadNames) network_->output_names.emplace_back(name);

  const int blob_shape[] = {1, 3, input_size_, input_size_};
  blob_.create(4, blob_shape, CV_32F);
  rgb_.create(input_size_, input_size_, CV_8UC3);
}

KeypointDetector::~KeypointDetector() = default;

void KeypointDetector::MakeInput(const cv::Mat& bgr, const SquareCrop& crop, cv::Mat* rgb) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw InputError("keypoint detector: the frame must be a non-empty 8-bit colour image");
  }
  if (!(crop.side > 0) || !std::isfinite(crop.side) || !std::isfinite(crop.centre_x) ||
      !std::isfinite(crop.centre_y)) {
    throw InputError("keypoint detector: the crop needs a finite centre and a side > 0");
  }
  // Destination pixel j (centre j + 0.5 of the crop's S) samples the image at
  // u = x0 + (j + 0.5) * side / S, i.e. at array index u - 0.5, bilinearly;
  // pixels outside the image are black. Written here rather than with
  // cv::warpAffine, which allocates about 50 times per call.
  const int s = input_size_;
  const double step = crop.side / s;
  const double x0 = crop.centre_x - 0.5 * crop.side;
  const double y0 = crop.centre_y - 0.5 * crop.side;
  std::array<int, kMaxInputSize> col_index;
  std::array<float, kMaxInputSize> col_weight;
  for (int j = 0; j < s; ++j) {
    const double u = x0 + (j + 0.5) * step - 0.5;
    const double floor_u = std::floor(u);
    col_index[j] = static_cast<int>(std::clamp(floor_u, -2.0, static_cast<double>(bgr.cols)));
    col_weight[j] = static_cast<float>(u - floor_u);
  }
  rgb->create(s, s, CV_8UC3);
  const int width = bgr.cols;
  const int height = bgr.rows;
  for (int i = 0; i < s; ++i) {
    const double v = y0 + (i + 0.5) * step - 0.5;
    const double floor_v = std::floor(v);
    const int row = static_cast<int>(std::clamp(floor_v, -2.0, static_cast<double>(height)));
    const float wy = static_cast<float>(v - floor_v);
    const uint8_t* top = row >= 0 && row < height ? bgr.ptr<uint8_t>(row) : nullptr;
    const uint8_t* bottom = row + 1 >= 0 && row + 1 < height ? bgr.ptr<uint8_t>(row + 1) : nullptr;
    uint8_t* out = rgb->ptr<uint8_t>(i);
    for (int j = 0; j < s; ++j) {
      const int col = col_index[j];
      const float wx = col_weight[j];
      const bool left_in = col >= 0 && col < width;
      const bool right_in = col + 1 >= 0 && col + 1 < width;
      for (int c = 0; c < 3; ++c) {
        const float tl = top && left_in ? top[3 * col + c] : 0.0f;
        const float tr = top && right_in ? top[3 * col + 3 + c] : 0.0f;
        const float bl = bottom && left_in ? bottom[3 * col + c] : 0.0f;
        const float br = bottom && right_in ? bottom[3 * col + 3 + c] : 0.0f;
        const float upper = tl + wx * (tr - tl);
        const float lower = bl + wx * (br - bl);
        const float value = upper + wy * (lower - upper);
        out[3 * j + 2 - c] = static_cast<uint8_t>(std::min(value + 0.5f, 255.0f));  // BGR -> RGB
      }
    }
  }
}

const Detection& KeypointDetector::Detect(const cv::Mat& bgr, const SquareCrop& crop) {
  MakeInput(bgr, crop, &rgb_);
  return DetectInput(rgb_, crop);
}

const Detection& KeypointDetector::DetectInput(const cv::Mat& rgb, const SquareCrop& crop) {
  if (rgb.type() != CV_8UC3 || rgb.rows != input_size_ || rgb.cols != input_size_) {
    throw InputError("keypoint detector: the input must be " + std::to_string(input_size_) + "x" +
                     std::to_string(input_size_) + " 8-bit RGB");
  }
  // Interleaved RGB bytes to the planar float blob.
  float* r = blob_.ptr<float>(0, 0);
  float* g = blob_.ptr<float>(0, 1);
  float* b = blob_.ptr<float>(0, 2);
  for (int row = 0; row < input_size_; ++row) {
    const uint8_t* p = rgb.ptr<uint8_t>(row);
    const int base = row * input_size_;
    for (int col = 0; col < input_size_; ++col) {
      r[base + col] = p[3 * col];
      g[base + col] = p[3 * col + 1];
      b[base + col] = p[3 * col + 2];
    }
  }
  network_->net.setInput(blob_);
  network_->net.forward(outputs_, network_->output_names);
  TAKEOFF_CHECK(outputs_.size() == kHeadNames.size());
  const int cells = heatmap_size_;
  detection_.heads.heatmaps = outputs_[0];
  detection_.heads.centre = outputs_[1];
  detection_.heads.regression = outputs_[2];
  detection_.heads.offsets = outputs_[3];
  CheckBlob(detection_.heads.heatmaps, kNumCocoKeypoints, cells, kHeadNames[0]);
  CheckBlob(detection_.heads.centre, 1, cells, kHeadNames[1]);
  CheckBlob(detection_.heads.regression, 2 * kNumCocoKeypoints, cells, kHeadNames[2]);
  CheckBlob(detection_.heads.offsets, 2 * kNumCocoKeypoints, cells, kHeadNames[3]);
  Decode(detection_.heads, crop, &detection_);
  return detection_;
}

void KeypointDetector::Decode(const Heads& heads, const SquareCrop& crop,
                              Detection* detection) const {
  const int cells = heatmap_size_;
  CheckBlob(heads.heatmaps, kNumCocoKeypoints, cells, kHeadNames[0]);
  CheckBlob(heads.centre, 1, cells, kHeadNames[1]);
  CheckBlob(heads.regression, 2 * kNumCocoKeypoints, cells, kHeadNames[2]);
  CheckBlob(heads.offsets, 2 * kNumCocoKeypoints, cells, kHeadNames[3]);
  // Every step in float32, in the graph's order, so the arg-maxes agree with
  // TensorFlow's; ties go to the first cell in row-major order, as ArgMax.
  const int count = cells * cells;
  const float* centre = heads.centre.ptr<float>(0, 0);
  int best = 0;
  float best_value = -std::numeric_limits<float>::infinity();
  for (int i = 0; i < count; ++i) {
    const float value = centre[i] * centre_weight_[i];
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  const int centre_row = best / cells;
  const int centre_col = best - centre_row * cells;
  detection->crop = crop;
  detection->centre_row = centre_row;
  detection->centre_col = centre_col;
  detection->centre_score = centre[best];

  float score_sum = 0;
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    const float guess_row =
        static_cast<float>(centre_row) + Heads::At(heads.regression, 2 * k, centre_row, centre_col);
    const float guess_col = static_cast<float>(centre_col) +
                            Heads::At(heads.regression, 2 * k + 1, centre_row, centre_col);
    const float* heat = heads.heatmaps.ptr<float>(0, k);
    int best_k = 0;
    float best_k_value = -std::numeric_limits<float>::infinity();
    for (int row = 0; row < cells; ++row) {
      const float dy = static_cast<float>(row) - guess_row;
      const float dy2 = dy * dy;
      const float* heat_row = heat + row * cells;
      for (int col = 0; col < cells; ++col) {
        const float dx = static_cast<float>(col) - guess_col;
        const float dx2 = dx * dx;
        const float distance = std::sqrt(dy2 + dx2) + distance_offset_;
        const float value = heat_row[col] / distance;
        if (value > best_k_value) {
          best_k_value = value;
          best_k = row * cells + col;
        }
      }
    }
    const int row = best_k / cells;
    const int col = best_k - row * cells;
    const float y =
        (static_cast<float>(row) + Heads::At(heads.offsets, 2 * k, row, col)) * scale_y_;
    const float x =
        (static_cast<float>(col) + Heads::At(heads.offsets, 2 * k + 1, row, col)) * scale_x_;
    DetectedKeypoint& out = detection->keypoints[k];
    out.x = crop.centre_x - 0.5 * crop.side + static_cast<double>(x) * crop.side;
    out.y = crop.centre_y - 0.5 * crop.side + static_cast<double>(y) * crop.side;
    out.score = heat[best_k];
    score_sum += out.score;
  }
  detection->mean_score = score_sum / kNumCocoKeypoints;
}

cv::Point2d KeypointDetector::CellToImage(const SquareCrop& crop, double row, double col) const {
  return {crop.centre_x - 0.5 * crop.side + col * scale_x_ * crop.side,
          crop.centre_y - 0.5 * crop.side + row * scale_y_ * crop.side};
}

cv::Point2d KeypointDetector::ImageToCell(const SquareCrop& crop,
                                          const cv::Point2d& image_point) const {
  return {(image_point.x - crop.centre_x + 0.5 * crop.side) / (crop.side * scale_x_),
          (image_point.y - crop.centre_y + 0.5 * crop.side) / (crop.side * scale_y_)};
}

float KeypointDetector::HeatmapAt(const Detection& detection, CocoKeypoint coco,
                                  const cv::Point2d& image_point) const {
  const cv::Point2d cell = ImageToCell(detection.crop, image_point);
  const int cells = heatmap_size_;
  if (!(cell.x > -1 && cell.y > -1 && cell.x < cells && cell.y < cells)) return 0.0f;
  const int col = static_cast<int>(std::floor(cell.x));
  const int row = static_cast<int>(std::floor(cell.y));
  const double fx = cell.x - col, fy = cell.y - row;
  const int k = static_cast<int>(coco);
  const auto at = [&](int r, int c) -> double {
    return r >= 0 && c >= 0 && r < cells && c < cells ? Heads::At(detection.heads.heatmaps, k, r, c)
                                                      : 0.0;
  };
  const double upper = at(row, col) + fx * (at(row, col + 1) - at(row, col));
  const double lower = at(row + 1, col) + fx * (at(row + 1, col + 1) - at(row + 1, col));
  return static_cast<float>(upper + fy * (lower - upper));
}

}  // namespace takeoff::cue
