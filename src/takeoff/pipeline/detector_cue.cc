#include "takeoff/pipeline/detector_cue.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "takeoff/core/error.h"
#include "takeoff/cue/crop.h"

namespace takeoff::pipeline {

void DetectorCueOptions::Check() const {
  detector.Check();
  CheckOption(margin >= 1, "cue.margin", margin, "must be >= 1");
  CheckOption(min_peak >= 0 && min_peak <= 1, "cue.min_peak", min_peak, "must be in [0, 1]");
  CheckOption(min_separation >= 1, "cue.min_separation", min_separation, "must be >= 1");
}

namespace {

using cue::CocoKeypoint;
using track::CueJoint;

struct JointPair {
  CueJoint joint;
  CocoKeypoint coco;
};
constexpr JointPair kJoints[] = {
    {CueJoint::kNose, CocoKeypoint::kNose},
    {CueJoint::kLeftShoulder, CocoKeypoint::kLeftShoulder},
    {CueJoint::kRightShoulder, CocoKeypoint::kRightShoulder},
    {CueJoint::kLeftElbow, CocoKeypoint::kLeftElbow},
    {CueJoint::kRightElbow, CocoKeypoint::kRightElbow},
    {CueJoint::kLeftWrist, CocoKeypoint::kLeftWrist},
    {CueJoint::kRightWrist, CocoKeypoint::kRightWrist},
    {CueJoint::kLeftHip, CocoKeypoint::kLeftHip},
    {CueJoint::kRightHip, CocoKeypoint::kRightHip},
    {CueJoint::kLeftKnee, CocoKeypoint::kLeftKnee},
    {CueJoint::kRightKnee, CocoKeypoint::kRightKnee},
    {CueJoint::kLeftAnkle, CocoKeypoint::kLeftAnkle},
    {CueJoint::kRightAnkle, CocoKeypoint::kRightAnkle},
};

// The face points, in track::FacePoint's order.
constexpr CocoKeypoint kFace[track::kNumFacePoints] = {CocoKeypoint::kNose, CocoKeypoint::kLeftEye,
                                                       CocoKeypoint::kRightEye, CocoKeypoint::kLeftEar,
                                                       CocoKeypoint::kRightEar};

}  // namespace

void CandidatesFromHeads(const cue::KeypointDetector& detector, const cue::Detection& detection,
                         const DetectorCueOptions& options, track::KeypointEvidence* out) {
  out->Clear();
  const int cells = detector.heatmap_size();
  out->cell_px = static_cast<float>(detection.crop.side / cells);
  const cue::Heads& heads = detection.heads;
  for (const JointPair& pair : kJoints) {
    const int k = static_cast<int>(pair.coco);
    // MoveNet's own choice first.
    const cue::DetectedKeypoint& decoded = detection.keypoints[k];
    const cv::Point2d decoded_cell = detector.ImageToCell(detection.crop, {decoded.x, decoded.y});
    if (decoded.score >= options.min_peak) {
      out->Add(pair.joint, Eigen::Vector2f(static_cast<float>(decoded.x), static_cast<float>(decoded.y)),
               decoded.score);
    }
    // Then the heatmap's other local maxima, away from the ones taken.
    const float* heat = heads.heatmaps.ptr<float>(0, k);
    for (int row = 0; row < cells; ++row) {
      for (int col = 0; col < cells; ++col) {
        const float value = heat[row * cells + col];
        if (value < options.min_peak) continue;
        bool peak = true;
        for (int dr = -1; dr <= 1 && peak; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int r = row + dr;
            const int c = col + dc;
            if ((dr == 0 && dc == 0) || r < 0 || c < 0 || r >= cells || c >= cells) continue;
            if (heat[r * cells + c] > value) {
              peak = false;
              break;
            }
          }
        }
        if (!peak) continue;
        if (std::max(std::abs(col - decoded_cell.x), std::abs(row - decoded_cell.y)) <
            options.min_separation) {
          continue;
        }
        const double y = row + cue::Heads::At(heads.offsets, 2 * k, row, col);
        const double x = col + cue::Heads::At(heads.offsets, 2 * k + 1, row, col);
        const cv::Point2d p = detector.CellToImage(detection.crop, y, x);
        out->Add(pair.joint, Eigen::Vector2f(static_cast<float>(p.x), static_cast<float>(p.y)), value);
      }
    }
  }
  // The face: MoveNet's decoded points as they are, whatever their score.
  for (int f = 0; f < track::kNumFacePoints; ++f) {
    const cue::DetectedKeypoint& decoded = detection.keypoints[static_cast<int>(kFace[f])];
    out->face[f] = {Eigen::Vector2f(static_cast<float>(decoded.x), static_cast<float>(decoded.y)), decoded.score};
  }
}

DetectorCue::DetectorCue(const DetectorCueOptions& options) : options_(options), detector_(options.detector) {
  options_.Check();
}

bool DetectorCue::Detect(int64_t /*index*/, const cv::Mat& image, const cv::Rect& hint,
                         track::KeypointEvidence* out) {
  cue::SquareCrop crop = cue::WholeFrameCrop(image.size());
  if (hint.area() > 0) {
    crop.centre_x = hint.x + 0.5 * hint.width;
    crop.centre_y = hint.y + 0.5 * hint.height;
    crop.side = options_.margin * std::max(hint.width, hint.height);
  }
  last_ = &detector_.Detect(image, crop);
  CandidatesFromHeads(detector_, *last_, options_, out);
  return !out->empty();
}

std::unique_ptr<DetectorCue> MakeDetectorCue(const std::string& name, std::string* note) {
  std::string chosen = name;
  if (chosen == "auto") {
    const std::filesystem::path dir = cue::DefaultModelDir();
    const bool installed = std::filesystem::exists(dir / "movenet-lightning.onnx");
    chosen = installed ? "movenet-lightning" : "none";
    if (!installed && note != nullptr) {
      *note = "no keypoint model in " + dir.string() +
              " (scripts/setup_models.sh installs it); tracking without the learned cue";
    }
  }
  if (chosen == "none") return nullptr;
  DetectorCueOptions options;
  if (chosen == "movenet-lightning") {
    options.detector.model = cue::MovenetModel::kLightning;
  } else if (chosen == "movenet-thunder") {
    options.detector.model = cue::MovenetModel::kThunder;
  } else {
    throw UsageError("--cue: expected auto, none, movenet-lightning or movenet-thunder, got '" + name + "'");
  }
  return std::make_unique<DetectorCue>(options);
}

cv::Rect CueHint(const vision::Evidence& evidence, const track::Tracker* tracker) {
  cv::Rect box = evidence.status.no_person ? cv::Rect() : evidence.status.athlete_box;
  if (tracker != nullptr) {
    const cv::Rect expected = tracker->ExpectedBox();
    if (expected.area() > 0) box = (box & expected).area() > 0 ? (box & expected) : expected;
  }
  return box;
}

}  // namespace takeoff::pipeline
