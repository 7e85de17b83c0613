#pragma once

// Pose files for the pipeline tests: a synthetic series (tests/biomech's
// exact-physics jumps) written in the analysis.json layout, as a truth file
// of a synthetic clip would be.

#include <string>

#include "takeoff/io/analysis_file.h"
#include "tests/biomech/synthetic_jump.h"

namespace takeoff::testing {

// The series as a "takeoff-truth" file: every valid sample a tracked frame
// with keypoints_3d, com and principal axis; invalid samples lost frames
// with nulls. One jump record per truth jump, labelled `skill`.
inline io::AnalysisFile PoseFileOf(const SyntheticSeries& synthetic,
                                   io::Skill skill = io::Skill::kSplitLeap) {
  io::AnalysisFile file;
  file.format = io::AnalysisFormat::kTruth;
  file.video = {"clip.mp4", synthetic.series.fps, 320, 240,
                static_cast<int64_t>(synthetic.series.samples.size())};
  file.camera.image_width = 320;
  file.camera.image_height = 240;
  file.camera.fx = file.camera.fy = 277.0;
  file.camera.cx = 160.0;
  file.camera.cy = 120.0;
  file.camera.pose = io::CameraPose{1.1, -4.0, 0.0};
  file.athlete = {1.65, 55.0, io::Sex::kFemale};
  for (int k = 0; k < synthetic.series.size(); ++k) {
    const BodySample& sample = synthetic.series.samples[k];
    io::FrameRecord frame;
    frame.frame = k;
    frame.time_s = k / synthetic.series.fps;
    frame.status = sample.valid ? io::FrameStatus::kTracked : io::FrameStatus::kLost;
    frame.confidence = sample.valid ? 1.0 : 0.0;
    if (sample.valid) {
      frame.keypoints_3d = sample.keypoints_in_world;
      frame.com = sample.com_in_world;
      frame.principal_axis = Eigen::Vector3d::UnitZ();
    }
    frame.phase = io::Phase::kOther;
    file.frames.push_back(frame);
  }
  for (const SyntheticJumpTruth& truth : synthetic.truth) {
    io::JumpRecord jump;
    jump.skill = skill;
    jump.skill_confidence = 1.0;
    jump.start_frame = jump.takeoff_frame = truth.takeoff_frame;
    jump.landing_frame = jump.end_frame = truth.landing_frame;
    jump.takeoff_time_s = truth.takeoff_time_s;
    jump.landing_time_s = truth.landing_time_s;
    jump.flight_time_s = truth.flight_time_s;
    file.jumps.push_back(jump);
  }
  return file;
}

}  // namespace takeoff::testing
