#include "takeoff/pipeline/pose_analysis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <string_view>
#include <utility>
#include <vector>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"
#include "takeoff/pipeline/frame_angles.h"
#include "takeoff/pipeline/recognition.h"
#include "takeoff/track/camera_setup.h"

namespace takeoff::pipeline {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Frame numbers beyond this are refused (a series holds one sample per frame).
constexpr int64_t kMaxSeriesFrames = 10'000'000;

bool UsablePose(const io::FrameRecord& frame) {
  return frame.status == io::FrameStatus::kTracked && frame.keypoints_3d.has_value() &&
         frame.com.has_value();
}

io::Phase ToFilePhase(Phase phase) {
  const std::optional<io::Phase> parsed = io::ParsePhase(PhaseName(phase));
  TAKEOFF_CHECK(parsed.has_value());
  return *parsed;
}

// The input jump whose [takeoff_frame, landing_frame] overlaps the flight
// [takeoff, landing] the most (by frames in common), if any overlaps.
const io::JumpRecord* OverlappingJump(const std::vector<io::JumpRecord>& jumps, int64_t takeoff,
                                      int64_t landing) {
  const io::JumpRecord* best = nullptr;
  int64_t best_overlap = 0;
  for (const io::JumpRecord& jump : jumps) {
    const int64_t overlap =
        std::min(landing, jump.landing_frame) - std::max(takeoff, jump.takeoff_frame) + 1;
    if (overlap > best_overlap) {
      best_overlap = overlap;
      best = &jump;
    }
  }
  return best;
}

io::WhatIfRecord ToWhatIfRecord(const FlightOutcome& outcome) {
  io::WhatIfRecord row;
  row.takeoff_angle_deg = outcome.angle_rad * kDegPerRad;
  row.height_m = outcome.height_m;
  row.distance_m = outcome.distance_m;
  row.flight_time_s = outcome.flight_time_s;
  return row;
}

bool Finite(const io::WhatIfRecord& row) {
  return std::isfinite(row.takeoff_angle_deg) && std::isfinite(row.height_m) &&
         std::isfinite(row.distance_m) && std::isfinite(row.flight_time_s);
}

// The jump's "rotation" object: the angular-momentum analysis
// (docs/biomechanics.md names each field); non-finite values are left out.
std::map<std::string, double> RotationFields(const FlightDynamics& d, const WhatIfAnalysis& w) {
  std::map<std::string, double> r;
  auto put = [&](const std::string& name, double value) {
    if (std::isfinite(value)) r[name] = value;
  };
  put("angular_momentum_kgm2ps", d.somersault_angular_momentum);
  put("angular_momentum_spread_kgm2ps", d.angular_momentum_spread);
  put("flight_inertia_kgm2", d.mean_inertia);
  put("predicted_somersault_deg", d.predicted_somersault_rad * kDegPerRad);
  put("measured_minus_predicted_deg", d.measured_minus_predicted_rad * kDegPerRad);
  for (int k = 0; k < kNumFlightShapes; ++k) {
    const std::string shape = FlightShapeName(static_cast<FlightShape>(k));
    put(shape + "_inertia_kgm2", d.shape_inertia[k]);
    if (w.measured.rotation_known) {
      put(shape + "_somersault_deg", w.shape_somersault_rad[k] * kDegPerRad);
    }
  }
  const NextHalfTurn& next = w.next_half_turn;
  if (next.valid) {
    put("next_half_turn_deg", next.target_rad * kDegPerRad);
    put("next_half_turn_flight_time_s", next.flight_time_s);
    put("next_half_turn_angular_momentum_kgm2ps", next.angular_momentum);
    if (next.angle_rad) put("next_half_turn_takeoff_angle_deg", *next.angle_rad * kDegPerRad);
    if (next.speed_mps) put("next_half_turn_takeoff_speed_mps", *next.speed_mps);
  }
  return r;
}

// The file record of one measured jump, what-if included.
io::JumpRecord ToJumpRecord(const JumpMetrics& m, const std::vector<io::JumpRecord>& input_jumps,
                            const recognize::RecognizedJump* recognized,
                            const PoseAnalysisOptions& options) {
  io::JumpRecord j;
  j.takeoff_frame = m.takeoff_frame;
  j.landing_frame = std::max(m.landing_frame, m.takeoff_frame);
  j.start_frame = m.start_frame >= 0 ? std::min(m.start_frame, m.takeoff_frame) : m.takeoff_frame;
  j.end_frame = std::max<int64_t>(m.end_frame, j.landing_frame);
  if (recognized) {
    j.skill = io::ParseSkill(recognized->skill).value_or(io::Skill::kUnknown);
    j.skill_confidence = std::clamp(recognized->confidence, 0.0, 1.0);
    j.start_frame = std::min<int64_t>(recognized->start_frame, j.takeoff_frame);
    j.end_frame = std::max<int64_t>(recognized->end_frame, j.landing_frame);
  } else if (const io::JumpRecord* known =
                 OverlappingJump(input_jumps, j.takeoff_frame, j.landing_frame)) {
    j.skill = known->skill;
    j.skill_confidence = known->skill_confidence;
  } else {
    j.skill = io::Skill::kUnknown;
    j.skill_confidence = 0.0;
  }
  j.takeoff_time_s = m.takeoff_time_s;
  j.landing_time_s = std::max(m.landing_time_s, m.takeoff_time_s);
  j.flight_time_s = std::max(m.flight_time_s, 0.0);
  j.takeoff_velocity_mps = m.takeoff_velocity_mps;
  j.takeoff_speed_mps = m.takeoff_speed_mps;
  j.takeoff_angle_deg = m.takeoff_angle_rad * kDegPerRad;
  j.height_m = m.height_m;
  j.height_from_flight_time_m = m.height_from_flight_time_m;
  j.com_peak_height_m = m.com_peak_height_m;
  j.distance_m = m.distance_m;
  j.somersault_deg = m.somersault_rad * kDegPerRad;
  j.twist_deg = m.twist_rad * kDegPerRad;
  j.max_split_deg = m.max_split_rad * kDegPerRad;
  j.base_of_support_at_takeoff_m = m.base_of_support_at_takeoff_m;
  j.rests_on_lost_frames = m.rests_on_lost_frames;
  j.num_lost_flight_frames = m.num_lost_flight_frames;
  j.low_confidence = m.low_confidence;
  j.low_confidence_frames.assign(m.low_confidence_frames.begin(), m.low_confidence_frames.end());
  j.low_confidence_reasons = m.low_confidence_reasons;

  const WhatIfAnalysis what_if =
      AnalyzeWhatIf(TakeoffConditionsOf(m), GoalForSkill(io::SkillName(j.skill)), options.what_if);
  const bool turns = what_if.measured.rotation_known;
  for (const FlightOutcome& outcome : what_if.same_speed) {
    io::WhatIfRecord row = ToWhatIfRecord(outcome);
    if (turns && std::isfinite(outcome.somersault_rad)) {
      row.somersault_deg = outcome.somersault_rad * kDegPerRad;
    }
    if (Finite(row)) j.what_if.push_back(row);
  }
  if (m.dynamics.valid) j.rotation = RotationFields(m.dynamics, what_if);
  if (options.tradeoff_rows) {
    for (const FlightOutcome& outcome : what_if.with_tradeoff) {
      io::WhatIfRecord row = ToWhatIfRecord(outcome);
      if (turns && std::isfinite(outcome.somersault_rad)) {
        row.somersault_deg = outcome.somersault_rad * kDegPerRad;
      }
      if (Finite(row) && std::isfinite(outcome.speed_mps)) {
        j.what_if_tradeoff.push_back({row, outcome.speed_mps});
      }
    }
  }
  if (!what_if.advice.empty()) j.advice = what_if.advice;
  if (std::isfinite(what_if.best_for_goal.angle_rad)) {
    j.optimum_angle_deg = what_if.best_for_goal.angle_rad * kDegPerRad;
  }
  return j;
}

}  // namespace

void PoseAnalysisOptions::Check() const {
  jumps.Check();
  what_if.Check();
  recognizer.Check();
  if (fps) CheckOption(*fps > 0.0 && std::isfinite(*fps), "fps", *fps, "fps > 0");
}

BodySeries BodySeriesFromAnalysisFile(const io::AnalysisFile& poses, double fps) {
  CheckOption(fps > 0.0 && std::isfinite(fps), "fps", fps, "fps > 0");
  BodySeries series;
  series.fps = fps;
  int64_t num_samples = 0;
  for (const io::FrameRecord& frame : poses.frames) {
    if (frame.frame < 0 || frame.frame >= kMaxSeriesFrames) {
      throw InputError("frame number " + std::to_string(frame.frame) + " is outside [0, " +
                       std::to_string(kMaxSeriesFrames) + ")");
    }
    num_samples = std::max(num_samples, frame.frame + 1);
  }
  series.samples.resize(static_cast<size_t>(num_samples));
  for (int64_t k = 0; k < num_samples; ++k) series.samples[k].time_s = k / fps;
  std::vector<bool> seen(static_cast<size_t>(num_samples), false);
  for (const io::FrameRecord& frame : poses.frames) {
    if (seen[frame.frame]) {
      throw InputError("frame " + std::to_string(frame.frame) + " appears twice in .frames");
    }
    seen[frame.frame] = true;
    if (!UsablePose(frame)) continue;
    BodySample& sample = series.samples[frame.frame];
    sample.valid = true;
    sample.keypoints_in_world = *frame.keypoints_3d;
    sample.com_in_world = *frame.com;
    sample.confidence = frame.confidence;
    if (frame.principal_axis) sample.principal_axis = frame.principal_axis->normalized();
  }
  return series;
}

PoseAnalysis AnalyzePoses(const io::AnalysisFile& poses, const PoseAnalysisOptions& options) {
  io::AnalysisFile copy = poses;
  return AnalyzePoses(std::move(copy), options);
}

PoseAnalysis AnalyzePoses(io::AnalysisFile&& poses, const PoseAnalysisOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  options.Check();
  const double fps = options.fps.value_or(poses.video.fps);
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw InputError("the poses have no frame rate (video.fps = " + std::to_string(fps) +
                     "); give one with --fps");
  }

  PoseAnalysis result;
  const BodySeries series = BodySeriesFromAnalysisFile(poses, fps);
  JumpAnalysisOptions jump_options = options.jumps;  // the athlete's mass model for the rotation
  if (poses.athlete.mass_kg > 0.0) jump_options.metrics.body.mass_kg = poses.athlete.mass_kg;
  jump_options.metrics.body.sex = poses.athlete.sex == io::Sex::kMale ? Sex::kMale : Sex::kFemale;
  // The file's camera, when it is placed above the floor, gives tracked
  // flights their depth from the stance (biomech/flight_depth.h).
  const io::CameraFile& camera = poses.camera;
  if (options.camera_depth && !jump_options.metrics.camera_centre_m && camera.pose &&
      camera.image_width > 0 && camera.image_height > 0 && camera.fx > 0.0 && camera.fy > 0.0) {
    jump_options.metrics.camera_centre_m = track::CameraOf(camera).world_from_camera().translation;
  }
  result.jumps = AnalyzeJumps(series, jump_options);
  recognize::Recognition recognition;
  if (options.recognize_skills && result.jumps.success) {
    recognition = RecognizeSeries(series, result.jumps, options.skill_model, options.recognizer);
  }
  const bool recognized = recognition.success &&
                          recognition.jumps.size() == result.jumps.jumps.size();
  if (recognized) {
    // The recognizer's phases on valid frames (lost frames stay "other").
    for (int k = 0; k < series.size(); ++k) {
      if (series.samples[k].valid) result.jumps.phases.phases[k] = recognition.phases[k];
    }
  }

  io::AnalysisFile& out = result.analysis;
  out.format = io::AnalysisFormat::kAnalysis;
  out.version = 1;
  out.video = poses.video;
  out.video.fps = fps;
  out.camera = poses.camera;
  out.athlete = poses.athlete;
  out.frames = std::move(poses.frames);
  poses.frames.clear();
  for (io::FrameRecord& frame : out.frames) {
    frame.time_s = frame.frame / fps;
    frame.phase = ToFilePhase(result.jumps.phases.phases.at(frame.frame));
    if (!UsablePose(frame)) continue;
    if (frame.joint_angles_deg.empty()) {
      frame.joint_angles_deg = JointAnglesDegOfFrame(*frame.keypoints_3d);
    }
  }
  for (size_t i = 0; i < result.jumps.jumps.size(); ++i) {
    out.jumps.push_back(ToJumpRecord(result.jumps.jumps[i], poses.jumps,
                                     recognized ? &recognition.jumps[i] : nullptr, options));
  }

  PoseAnalysisSummary& summary = result.summary;
  summary.success = result.jumps.success;
  summary.num_frames = static_cast<int>(out.frames.size());
  summary.num_valid_frames = result.jumps.num_valid_frames;
  summary.num_jumps = static_cast<int>(out.jumps.size());
  for (const JumpMetrics& jump : result.jumps.jumps) {
    summary.num_jumps_on_lost_frames += jump.rests_on_lost_frames ? 1 : 0;
  }
  summary.recognized = recognized;
  summary.message = result.jumps.message;
  if (options.recognize_skills && !recognized) {
    summary.message += "; skills not recognised (" +
                       (recognition.message.empty() ? std::string("no jump analysis") : recognition.message) + ")";
  }
  summary.elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace takeoff::pipeline
