#pragma once

// The learned keypoint detector (cue/) as the tracker's KeypointSource: one
// MoveNet run per frame on a square crop around where the athlete is
// expected (the hint: the tracker's prediction or the silhouette), and its
// dense heatmaps turned into a few candidates per joint: MoveNet's own
// decoded keypoint first, then the other clear peaks of the same heatmap
// (the other leg, a second person), each refined by the offset head.

#include <memory>
#include <string>

#include "takeoff/cue/keypoint_detector.h"
#include "takeoff/track/keypoint_evidence.h"
#include "takeoff/track/tracker.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::pipeline {

struct DetectorCueOptions {
  cue::KeypointDetector::Options detector;
  double margin = 1.3;      // crop side = this x the hint's larger side, >= 1
  float min_peak = 0.1f;    // heatmap peaks below this are no candidates, [0, 1]
  int min_separation = 2;   // cells between two candidates of one joint, >= 1
  void Check() const;       // throws InvalidOptions naming the field
};

// The candidates of every tracker joint in `detection`'s heads (no allocation).
void CandidatesFromHeads(const cue::KeypointDetector& detector, const cue::Detection& detection,
                         const DetectorCueOptions& options, track::KeypointEvidence* out);

class DetectorCue : public track::KeypointSource {
 public:
  explicit DetectorCue(const DetectorCueOptions& options);
  bool Detect(int64_t index, const cv::Mat& image, const cv::Rect& hint, track::KeypointEvidence* out) override;
  // The last frame's detection (valid until the next Detect).
  const cue::Detection* last() const { return last_; }

 private:
  DetectorCueOptions options_;
  cue::KeypointDetector detector_;
  const cue::Detection* last_ = nullptr;
};

// The cue a `--cue` flag names: "none" (nullptr), "movenet-lightning",
// "movenet-thunder", or "auto": lightning when its model is installed
// (scripts/setup_models.sh), else none, with a one-line `*note` saying so.
// Throws UsageError for another name, InputError when a named model is missing.
std::unique_ptr<DetectorCue> MakeDetectorCue(const std::string& name, std::string* note);

// Where the detector should look in a frame: its silhouette box, kept to
// the tracker's expected box when there is one (another person merged into
// the silhouette does not drag the crop away). Empty when neither is known.
cv::Rect CueHint(const vision::Evidence& evidence, const track::Tracker* tracker);

}  // namespace takeoff::pipeline
