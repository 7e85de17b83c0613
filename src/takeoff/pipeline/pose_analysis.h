#pragma once

// The seam between poses and biomechanics: from an analysis.json-layout file
// whose frames carry 3D poses (a synthetic clip's truth, or a tracker's
// output) to a full "takeoff-analysis" file with every frame's phase and
// joint angles and every jump's metrics and what-if analysis
// (docs/formats.md, docs/biomechanics.md).
//
// A frame is used only when its status is "tracked" and it carries
// keypoints_3d and com; every other frame is lost to the biomechanics
// (BodySample::valid = false) and nothing is invented for it: its keypoints,
// COM and axis are copied as they were (null stays null), its phase is
// "other" (phases.h), and it gets no joint angles. A jump whose flight holds
// lost frames says so in "rests_on_lost_frames" and "num_lost_flight_frames".
//
// The skill of each jump, its confidence, its start and end frames and the
// phase of every valid frame come from the recognizer (recognize/,
// docs/recognition.md), constrained to biomech's contact-based take-off and
// landing frames, so the flight frames are exactly biomech's. Without a
// recognizer model (or with recognize_skills off) a jump keeps the skill and
// confidence of the input jump that overlaps its flight the most, if any,
// else "unknown" with confidence 0, and the phases are biomech's. The skill
// decides the what-if goal (GoalForSkill()).

#include <optional>
#include <string>

#include "takeoff/biomech/analysis.h"
#include "takeoff/biomech/what_if.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/motion/body_sample.h"
#include "takeoff/recognize/model.h"
#include "takeoff/recognize/recognizer.h"

namespace takeoff::pipeline {

// Options of AnalyzePoses().
struct PoseAnalysisOptions {
  JumpAnalysisOptions jumps;  // contact, jump metrics and phases
  WhatIfOptions what_if;      // what-if table and trade-off model
  // Frame rate of the poses; unset: the file's video.fps. When set, the
  // output's video.fps and every frame's time_s follow it. > 0.
  std::optional<double> fps;
  bool tradeoff_rows = true;  // also write the trade-off model's rows ("what_if_tradeoff")
  bool recognize_skills = true;  // skills and phases from the recognizer
  // Tracked (noisy) poses: the flight's depth from the file's camera and the
  // stance (JumpMetricsOptions::camera_centre_m), when the file's camera has a pose.
  bool camera_depth = true;
  // The recognizer's model; null: the one shipped in data/models/. Not owned.
  const recognize::RecognizerModel* skill_model = nullptr;
  recognize::RecognizerOptions recognizer;  // decoding options
  void Check() const;         // throws InvalidOptions naming the field
};

// Summary of AnalyzePoses().
struct PoseAnalysisSummary {
  bool success = false;              // false only when no frame carried a usable pose
  std::string message;               // one line: what was found, or why nothing was
  int num_frames = 0;                // frames in the input
  int num_valid_frames = 0;          // frames the biomechanics used
  int num_jumps = 0;                 // jumps found
  int num_jumps_on_lost_frames = 0;  // of those, jumps whose flight holds lost frames
  bool recognized = false;           // skills and phases came from the recognizer
  double elapsed_s = 0.0;            // wall time
};

// Result of AnalyzePoses().
struct PoseAnalysis {
  io::AnalysisFile analysis;  // "takeoff-analysis", ready for WriteAnalysisFile()
  JumpAnalysis jumps;         // the biomechanics in code units (radians), per series frame
  PoseAnalysisSummary summary;
};

// The body series of `poses` at `fps`: sample k is frame k (time k / fps),
// for k from 0 to the largest frame number; frames absent from the file or
// not usable (see above) are invalid samples. Throws InputError when frame
// numbers repeat or are negative, and InvalidOptions when fps <= 0.
BodySeries BodySeriesFromAnalysisFile(const io::AnalysisFile& poses, double fps);

// Runs the biomechanics on the poses of `poses` (any format) and returns the
// analysis. Throws InvalidOptions on bad options, InputError on a file whose
// frames cannot form a series (see BodySeriesFromAnalysisFile()) or which
// has no fps.
PoseAnalysis AnalyzePoses(const io::AnalysisFile& poses, const PoseAnalysisOptions& options);

// The same, moving the frames of `poses` into the result instead of copying
// them (a long video's records are held once, not twice); `poses` is left
// with no frames.
PoseAnalysis AnalyzePoses(io::AnalysisFile&& poses, const PoseAnalysisOptions& options);

}  // namespace takeoff::pipeline
