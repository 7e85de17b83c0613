#pragma once

// What a learned 2D keypoint detector says about one frame, in the form the
// tracker's observation model reads it: for each joint the detector knows,
// a few candidate image positions with their scores (the strongest peaks of
// its heatmap, not only the one it would decode), so a left/right swap or a
// second person leaves the right answer among the candidates.
//
// The detector itself lives elsewhere (cue/); the tracker only sees this.

#include <algorithm>
#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace takeoff::track {

// The joints a COCO-style detector reports that the body model has a point
// for (the eyes and ears are not scored: they add little to the nose's
// position; they travel beside, in KeypointEvidence::face). Each left joint
// is followed by its right one (the scorer pairs them).
enum class CueJoint : int {
  kNose = 0,
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftWrist,
  kRightWrist,
  kLeftHip,
  kRightHip,
  kLeftKnee,
  kRightKnee,
  kLeftAnkle,
  kRightAnkle,
};
inline constexpr int kNumCueJoints = 13;
inline constexpr int kMaxCueCandidates = 3;

// One candidate position of a joint.
struct CueCandidate {
  Eigen::Vector2f pixel = Eigen::Vector2f::Zero();  // formats.md pixels
  float score = 0;                                  // detector's belief, 0..1
};

// The face points a COCO-style detector reports, in its order. They are not
// scored against the body model (it has no eyes or ears); the start reads
// them for the athlete's facing (FaceCost in initialise.h).
enum class FacePoint : int { kNose = 0, kLeftEye, kRightEye, kLeftEar, kRightEar };
inline constexpr int kNumFacePoints = 5;

// One frame's detections. Fixed-size: filled per frame without allocation.
struct KeypointEvidence {
  std::array<std::array<CueCandidate, kMaxCueCandidates>, kNumCueJoints> candidates{};
  std::array<int, kNumCueJoints> count{};  // candidates per joint, 0..kMaxCueCandidates,
                                           // strongest first
  float cell_px = 1;  // the detector's resolution (heatmap cell) in image pixels, > 0
  // The detector's own decoded face points, score 0 where it gave none
  // (a file of keypoints, no detector). Beside the candidates, not among them.
  std::array<CueCandidate, kNumFacePoints> face{};

  void Clear() {
    count.fill(0);
    face.fill(CueCandidate());
  }
  bool empty() const {
    for (int c : count) {
      if (c > 0) return false;
    }
    return true;
  }
  // Adds a candidate, keeping the strongest kMaxCueCandidates in order.
  void Add(CueJoint joint, const Eigen::Vector2f& pixel, float score);
};

// Something that detects keypoints in frames: a learned detector, or a file
// of keypoints (a diagnostic). Called once per frame, in frame order, before
// the tracker sees the frame.
class KeypointSource {
 public:
  virtual ~KeypointSource() = default;
  // Fills `out` (cleared first) for frame `index` of BGR `image`; `hint` is
  // where the athlete is expected (empty when unknown). Returns false when
  // there is nothing to say (`out` then empty).
  virtual bool Detect(int64_t index, const cv::Mat& image, const cv::Rect& hint, KeypointEvidence* out) = 0;
};

}  // namespace takeoff::track
