#pragma once

// analysis.json (docs/formats.md): the output of `takeoff analyze`, and the
// ground truth of synthetic clips ("format": "takeoff-truth") in the same
// layout. Every field has the formats.md name; values that may be null in the
// file are std::optional here. Units are the file's: metres, seconds, degrees.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "takeoff/io/camera_file.h"
#include "takeoff/io/names.h"

namespace takeoff::io {

// Which of the two layouts a file declares.
enum class AnalysisFormat { kAnalysis, kTruth };

// "takeoff-analysis" or "takeoff-truth".
std::string_view AnalysisFormatName(AnalysisFormat format);

// Tracking state of a frame.
enum class FrameStatus { kInitialising, kTracked, kLost };

// "initialising", "tracked" or "lost".
std::string_view FrameStatusName(FrameStatus status);

// The analysed video.
struct VideoRecord {
  std::string path;
  double fps = 0.0;    // > 0
  int width = 0;       // pixels
  int height = 0;      // pixels
  int64_t frames = 0;  // number of frames
  bool operator==(const VideoRecord&) const = default;
};

// The athlete's anthropometric inputs.
struct AthleteRecord {
  double height_m = 0.0;  // standing height
  double mass_kg = 0.0;
  Sex sex = Sex::kFemale;
  bool operator==(const AthleteRecord&) const = default;
};

// Image keypoints (pixels) and world keypoints (metres), in kKeypointNames order.
using Keypoints2d = std::array<Eigen::Vector2d, kNumKeypoints>;
using Keypoints3d = std::array<Eigen::Vector3d, kNumKeypoints>;

// One entry of "frames".
struct FrameRecord {
  int64_t frame = 0;
  double time_s = 0.0;  // frame / fps
  FrameStatus status = FrameStatus::kInitialising;
  double confidence = 0.0;                      // 0..1
  std::optional<Keypoints2d> keypoints_2d;      // null when not tracked
  std::optional<Keypoints3d> keypoints_3d;      // world frame; null when not tracked
  std::optional<Eigen::Vector3d> com;           // world frame
  std::optional<Eigen::Vector3d> principal_axis;  // unit vector, world frame
  Phase phase = Phase::kOther;
  std::map<std::string, double> joint_angles_deg;
  bool operator==(const FrameRecord&) const = default;
};

// One entry of a jump's "what_if" list.
struct WhatIfRecord {
  double takeoff_angle_deg = 0.0;
  double height_m = 0.0;
  double distance_m = 0.0;
  double flight_time_s = 0.0;
  std::optional<double> somersault_deg;  // beyond formats.md' example: in the shape shown
  bool operator==(const WhatIfRecord&) const = default;
};

// Beyond formats.md: one entry of a jump's "what_if_tradeoff" list, a what-if
// row whose take-off speed follows the speed-angle trade-off model.
struct TradeoffWhatIfRecord {
  WhatIfRecord outcome;    // written as the what_if fields, in the same object
  double speed_mps = 0.0;  // take-off speed the model gives at that angle
  bool operator==(const TradeoffWhatIfRecord&) const = default;
};

// One entry of "jumps".
struct JumpRecord {
  Skill skill = Skill::kUnknown;
  double skill_confidence = 0.0;  // 0..1
  int64_t start_frame = 0;        // start <= takeoff <= landing <= end
  int64_t takeoff_frame = 0;
  int64_t landing_frame = 0;
  int64_t end_frame = 0;
  double takeoff_time_s = 0.0;
  double landing_time_s = 0.0;
  double flight_time_s = 0.0;
  Eigen::Vector3d takeoff_velocity_mps = Eigen::Vector3d::Zero();
  double takeoff_speed_mps = 0.0;
  double takeoff_angle_deg = 0.0;
  double height_m = 0.0;
  double height_from_flight_time_m = 0.0;
  double com_peak_height_m = 0.0;
  double distance_m = 0.0;
  double somersault_deg = 0.0;
  double twist_deg = 0.0;
  double max_split_deg = 0.0;
  double base_of_support_at_takeoff_m = 0.0;
  std::vector<WhatIfRecord> what_if;
  // Beyond formats.md, empty or absent when not computed:
  std::vector<TradeoffWhatIfRecord> what_if_tradeoff;  // written only when not empty
  std::optional<std::string> advice;              // one sentence from the what-if analysis
  std::optional<double> optimum_angle_deg;        // best take-off angle for the jump's goal
  std::optional<bool> rests_on_lost_frames;       // the flight contains lost frames
  std::optional<int64_t> num_lost_flight_frames;  // lost frames in [takeoff, landing]
  // A metric rests on lost or low-confidence frames or on a poor fit; the
  // frames concerned and one reason per cause (written with low_confidence).
  std::optional<bool> low_confidence;
  std::vector<int64_t> low_confidence_frames;
  std::vector<std::string> low_confidence_reasons;
  // The rotation from angular momentum, numbers by name (docs/biomechanics.md).
  std::map<std::string, double> rotation;  // written only when not empty
  bool operator==(const JumpRecord&) const = default;
};

// A whole analysis.json (or truth) file. "keypoints" is always kKeypointNames.
struct AnalysisFile {
  AnalysisFormat format = AnalysisFormat::kAnalysis;
  int version = 1;  // only version 1 exists
  VideoRecord video;
  CameraFile camera;
  AthleteRecord athlete;
  std::vector<FrameRecord> frames;
  std::vector<JumpRecord> jumps;
  bool operator==(const AnalysisFile&) const = default;
};

// Reads and validates `path`; throws takeoff::InputError whose message starts
// with `path` and names the JSON path, e.g.
// "analysis.json: .frames[3].keypoints_2d must be 17 pairs, got 16".
AnalysisFile ReadAnalysisFile(const std::string& path);

// Parses and validates analysis.json text; `label` starts every message.
AnalysisFile ParseAnalysisJson(std::string_view text, const std::string& label = "analysis.json");

// The file's text (pretty-printed, fields in formats.md order). Throws
// takeoff::LogicError when `analysis` would not pass the reader (NaN, a
// phase-less frame...), since that is a bug in the caller.
std::string AnalysisToJsonText(const AnalysisFile& analysis);

// Writes the file atomically (see atomic_file.h), the text of
// AnalysisToJsonText() streamed one frame at a time to the temporary file, so
// memory holds one frame's text, not the file's; throws LogicError as
// AnalysisToJsonText() does, and then leaves no file behind.
void WriteAnalysisFile(const std::string& path, const AnalysisFile& analysis);

}  // namespace takeoff::io
