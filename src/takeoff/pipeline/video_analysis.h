#pragma once

// `takeoff analyze` as a library call: video in, analysis.json out.
//
//   1. background: learned from the whole video (a first pass; the athlete
//      moves, the room does not), or read from --background;
//   2. evidence and tracking, frame by frame, in a second pass: the camera
//      comes from camera.json, or is estimated from the first whole, upright
//      silhouette (level camera, assumed field of view); the athlete's
//      stature from --athlete-height, or measured on that silhouette when the
//      camera pose is known;
//   3. every tracked frame's keypoints, COM, principal axis and joint angles
//      (track/frame_record.h); lost frames carry nothing;
//   4. the biomechanics of the tracked poses (pose_analysis.h): phases, jumps,
//      what-if.
// Memory: the tracking pass is bounded by the background samples and the
// tracker's lag, not by the video's length; everything it holds for images is
// freed before the whole-video passes (4.) start. What grows with the length
// is the frame records alone (about 2.3 KB a frame), held once: AnalyzePoses
// takes them instead of copying them, and analysis.json and the long coach
// outputs are streamed to their files, never built whole in memory.

#include <functional>
#include <optional>
#include <string>

#include "takeoff/body/anthropometry.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/camera_file.h"
#include "takeoff/pipeline/pose_analysis.h"
#include "takeoff/track/tracker.h"
#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::pipeline {

// What AnalyzeVideo needs besides the video.
struct VideoAnalysisOptions {
  std::optional<io::CameraFile> camera;  // camera.json; its pose may be absent
  std::optional<double> stature_m;       // athlete's height; unset: measured or default
  std::optional<double> mass_kg;         // unset: default for the sex
  Sex sex = Sex::kFemale;
  std::string background_path;           // image of the empty scene; "" = learn it
  // Diagnostics: a folder of silhouettes NNNN.png (0/255, numbered from 0000
  // like `takeoff synth`'s masks) that replace the computed ones, to measure
  // the tracker apart from the foreground extraction. "" = compute them.
  std::string silhouettes_dir;
  // A keypoint detector run on every frame before the tracker (the cue
  // term); nullptr = none. Not owned; must outlive the call.
  track::KeypointSource* keypoints = nullptr;
  vision::BackgroundLearnerOptions background;
  vision::EvidenceOptions evidence;
  track::TrackerOptions tracker;
  PoseAnalysisOptions biomech;
  bool progress = false;                 // progress bars on stderr
  void Check() const;                    // throws InvalidOptions naming the field
};

// What happened, for the user.
struct VideoAnalysisSummary {
  int64_t frames = 0;
  int64_t tracked_frames = 0;
  int64_t lost_frames = 0;
  int num_jumps = 0;
  bool camera_estimated = false;
  bool stature_measured = false;
  double elapsed_s = 0;
  double tracking_s = 0;   // wall time of the second pass (evidence + tracking)
  std::string message;     // one line
};

struct VideoAnalysis {
  io::AnalysisFile analysis;
  VideoAnalysisSummary summary;
};

// Analyses `video`. Throws InputError for unreadable input or a video in
// which no athlete is ever found (message says so), InvalidOptions for bad options.
VideoAnalysis AnalyzeVideo(const std::string& video, const VideoAnalysisOptions& options);

}  // namespace takeoff::pipeline
