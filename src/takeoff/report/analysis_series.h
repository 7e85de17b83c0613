#pragma once

// The per-frame view of an analysis that every coach output reads: frames by
// frame number (the file may skip or reorder them), the body series for the
// motion vector, and the confidence behind each jump metric.
//
// A frame is usable when it is "tracked" with keypoints_3d and com, as in
// pipeline/pose_analysis.h; every other frame is a gap and nothing is
// invented for it.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "takeoff/io/analysis_file.h"
#include "takeoff/motion/body_sample.h"

namespace takeoff::report {

// Whether the frame carries a pose the outputs may draw and measure.
bool UsablePose(const io::FrameRecord& frame);

// Frames of an analysis indexed by frame number, 0 .. num_frames()-1.
// Holds pointers into the analysis, which must outlive it.
class FrameTable {
 public:
  // Throws InputError for negative or repeated frame numbers.
  explicit FrameTable(const io::AnalysisFile& analysis);
  // One more than the largest frame number in the file, or video.frames if larger.
  int64_t num_frames() const { return static_cast<int64_t>(by_frame_.size()); }
  // The record of frame `k`, or null when the file has none.
  const io::FrameRecord* at(int64_t k) const {
    return k >= 0 && k < num_frames() ? by_frame_[static_cast<size_t>(k)] : nullptr;
  }
  // Number of frames whose record is missing or not usable.
  int64_t num_lost() const { return num_lost_; }

 private:
  std::vector<const io::FrameRecord*> by_frame_;
  int64_t num_lost_ = 0;
};

// The body series of the analysis at its video.fps: sample k is frame k;
// joint_angles_rad holds the body/joint_angles.h reported angles (rows in
// kReportedAngleNames order, radians) of each usable frame, NaN when a frame
// lacks one. Throws InputError when video.fps is not positive.
BodySeries BodySeriesOf(const io::AnalysisFile& analysis, const FrameTable& table);

// Confidence of a jump's metrics, 0..1: the mean tracking confidence of the
// frames each metric rests on, a missing or lost frame counting 0.
struct JumpConfidence {
  double takeoff = 0.0;  // frames takeoff_frame-2 .. takeoff_frame+2 (velocity, angle, speed)
  double flight = 0.0;  // frames takeoff_frame .. landing_frame (height, distance, rotation, split)
  double skill = 0.0;   // skill_confidence
  int64_t num_lost_flight_frames = 0;  // missing or lost frames in the flight
};

// Confidences of `jump` (see JumpConfidence).
JumpConfidence ConfidenceOf(const io::JumpRecord& jump, const FrameTable& table);

// The jump whose [start_frame, end_frame] holds frame `k`, else null.
const io::JumpRecord* JumpAt(const io::AnalysisFile& analysis, int64_t k);

// A stretch of frames the tracker was unsure of.
struct UnsureStretch {
  int64_t first_frame = 0;
  int64_t last_frame = 0;
  bool lost = false;  // true: frames lost (or missing); false: tracked below the threshold
};

// Maximal runs of frames that are lost, or tracked with confidence below
// `min_confidence`.
std::vector<UnsureStretch> UnsureStretches(const FrameTable& table, double min_confidence);

// A short human date: "2026-12-18 00:15 UTC" of a unix time.
std::string UtcTimeText(int64_t unix_time_s);

}  // namespace takeoff::report
