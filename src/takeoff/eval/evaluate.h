#pragma once

// Accuracy of an analysis against exact ground truth (a "takeoff-truth" file
// of a synthetic clip, docs/formats.md): keypoint errors in the image and the
// world, centre of mass, joint angles, jumps (every numeric metric and the
// skill) and phase boundaries. Every measure is defined in docs/eval.md.
//
// Frames are matched by frame index. Truth frames without keypoints are not
// evaluated; a truth frame whose result frame is missing, not "tracked" or
// without keypoints counts as not tracked (and as a PCK miss for each
// keypoint). A truth jump that no result jump overlaps is a miss. Nothing in
// the result can make Evaluate() fail: it only throws for bad options or a
// truth file that does not declare "takeoff-truth".

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "takeoff/io/analysis_file.h"

namespace takeoff::eval {

// Settings of Evaluate().
struct EvalOptions {
  // PCK radius as a fraction of the athlete's image height (docs/eval.md), in (0, 1].
  double pck_fraction = 0.05;
  // Throws takeoff::InvalidOptions naming the field, value and constraint.
  void Check() const;
};

// The numeric metrics of a jumps entry that eval compares, in this order.
inline constexpr int kNumJumpMetrics = 18;
// Names of the compared jump metrics (formats.md names; velocity split in x, y, z).
inline constexpr std::array<std::string_view, kNumJumpMetrics> kJumpMetricNames = {
    "takeoff_frame",          "landing_frame",
    "takeoff_time_s",         "landing_time_s",
    "flight_time_s",          "takeoff_velocity_x_mps",
    "takeoff_velocity_y_mps", "takeoff_velocity_z_mps",
    "takeoff_speed_mps",      "takeoff_angle_deg",
    "height_m",               "height_from_flight_time_m",
    "com_peak_height_m",      "distance_m",
    "somersault_deg",         "twist_deg",
    "max_split_deg",          "base_of_support_at_takeoff_m"};

// The jump metrics of one jumps entry, in kJumpMetricNames order.
std::array<double, kNumJumpMetrics> JumpMetricValues(const io::JumpRecord& jump);

// One truth jump and the result jump matched to it (if any).
struct JumpEval {
  int truth_index = 0;               // index in truth.jumps
  std::optional<int> result_index;   // index in result.jumps; nullopt = missed
  io::Skill truth_skill = io::Skill::kUnknown;
  std::optional<io::Skill> result_skill;  // nullopt when missed
  bool skill_match = false;               // matched and the same skill
  // Signed errors result - truth in kJumpMetricNames order; nullopt when missed.
  std::array<std::optional<double>, kNumJumpMetrics> errors;
};

// One phase change of the truth (phase of frame k differs from frame k-1).
struct PhaseBoundaryEval {
  int64_t truth_frame = 0;  // first frame of the new phase
  io::Phase from = io::Phase::kOther;
  io::Phase to = io::Phase::kOther;
  // |frame distance| to the nearest result change from `from` to `to`;
  // nullopt when the result has no such change (a miss).
  std::optional<int64_t> error_frames;
};

// The scalar measures of one clip (or their mean over clips); nullopt where
// undefined (no tracked frame, no truth jump, ...). Definitions: docs/eval.md.
struct ClipSummary {
  std::optional<double> fraction_tracked;  // tracked truth frames / truth frames
  std::optional<double> error_2d_px;       // mean 2D keypoint error over tracked frames
  std::optional<double> pck;               // PCK over all truth frames, misses count
  std::optional<double> mpjpe_mm;          // pelvis-aligned mean per-joint error
  std::optional<double> pa_mpjpe_mm;       // after a similarity (Procrustes) alignment
  std::optional<double> com_error_mm;      // mean |com_result - com_truth|
  std::optional<double> knee_rmse_deg;     // RMSE of knee flexion (both sides)
  std::optional<double> hip_rmse_deg;      // RMSE of hip flexion
  std::optional<double> elbow_rmse_deg;    // RMSE of elbow flexion
  std::optional<double> shoulder_rmse_deg; // RMSE of shoulder flexion
  std::optional<double> jump_recall;       // matched truth jumps / truth jumps
  std::optional<double> skill_accuracy;    // truth jumps matched with the right skill / truth jumps
  std::optional<double> phase_recall;      // truth phase changes found / truth phase changes
  std::optional<double> phase_error_frames;  // mean error_frames over the found changes
  // Mean |error| of each jump metric over the matched jumps.
  std::array<std::optional<double>, kNumJumpMetrics> jump_metric_mae;
};

// Everything measured on one clip.
struct ClipEval {
  std::string clip;                  // the clip's name (file or folder), for tables
  bool result_present = true;        // false: no result file; everything is a miss
  int64_t num_truth_frames = 0;      // truth frames with keypoints
  int64_t num_tracked_frames = 0;    // of those, tracked in the result
  int num_truth_jumps = 0;
  int num_result_jumps = 0;
  int num_matched_jumps = 0;
  ClipSummary summary;
  std::vector<JumpEval> jumps;       // one per truth jump, in truth order
  std::vector<PhaseBoundaryEval> phase_boundaries;  // in truth frame order
};

// Evaluates one clip. `result` may be anything the reader accepts (even empty).
// Throws takeoff::InputError when truth.format is not kTruth.
ClipEval EvaluateClip(const io::AnalysisFile& truth, const io::AnalysisFile& result,
                  const EvalOptions& options, const std::string& clip = "clip");

// One row per clip and their mean.
struct EvalReport {
  std::vector<ClipEval> clips;
  // Mean of each ClipSummary field over the clips where it is defined.
  ClipSummary mean;
};

// Builds the report of several clips (computes the mean row).
EvalReport Aggregate(std::vector<ClipEval> clips);

// The report of one clip: Aggregate({EvaluateClip(truth, result, options)}).
EvalReport Evaluate(const io::AnalysisFile& truth, const io::AnalysisFile& result,
                    const EvalOptions& options);

}  // namespace takeoff::eval
