#pragma once

// A diagnostic KeypointSource: the 2D keypoints of a formats.md file (an
// analysis or a synthetic clip's truth) served as if a detector had found
// them, one candidate per joint. With a truth file it measures what a
// perfect detector would give the tracker (`takeoff analyze --keypoints-file`),
// apart from any real detector's errors; with another tool's analysis it
// lets that tool's keypoints steer the tracker.

#include <string>
#include <vector>

#include "takeoff/io/analysis_file.h"
#include "takeoff/track/keypoint_evidence.h"

namespace takeoff::pipeline {

class KeypointFileSource : public track::KeypointSource {
 public:
  // Reads `path` (throws InputError naming it when unreadable).
  explicit KeypointFileSource(const std::string& path, float score = 0.9f);
  bool Detect(int64_t index, const cv::Mat& image, const cv::Rect& hint, track::KeypointEvidence* out) override;

 private:
  std::vector<io::FrameRecord> frames_;  // indexed by frame where possible
  float score_;
};

// The record of frame `index` in `frames`, or nullptr.
const io::FrameRecord* FindFrame(const std::vector<io::FrameRecord>& frames, int64_t index);

}  // namespace takeoff::pipeline
