#pragma once

// `takeoff evidence`: what the tracker sees of a video, written out.
//
// Writes DIR/masks/NNNN.png (the silhouette of every frame, 0/255, numbered
// from 0000 like the masks of `takeoff synth`), DIR/preview.mp4 (frame and
// silhouette side by side) and DIR/status.csv (one line per frame: the
// FrameStatus flags and figures). The background is learned from the video
// itself (a first pass over all its frames) unless an image of the empty
// scene is given.

#include <string>

#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::vision {

// What ExportEvidence reads and writes.
// The background model of an image of the empty scene at `path`, which must
// have the video's size; InputError with one line otherwise.
BackgroundModel LoadBackgroundImage(const std::string& path, const cv::Size& video_size);

struct ExportOptions {
  std::string background_path;   // image of the empty scene; "" = learn from the video
  bool write_preview = true;     // DIR/preview.mp4
  bool progress = true;          // progress bars on stderr (terminals only)
  BackgroundLearner::Options background;  // how to learn the background
  EvidenceExtractor::Options evidence;    // how to find the athlete
  void Check() const;            // throws InvalidOptions naming the field
};

// What ExportEvidence did.
struct ExportSummary {
  int frames = 0;                // frames processed
  int no_person_frames = 0;      // frames per raised flag
  int several_people_frames = 0;
  int moving_camera_frames = 0;
  int lighting_change_frames = 0;
  int cut_by_border_frames = 0;
  BackgroundSummary background;  // how the background was learned (zeros when given)
  double seconds = 0;            // wall time
  std::string message;           // one line for the user
};

// Runs the evidence of `video` (an OpenVideo spec) into `out_dir` (created
// if needed). Throws InputError for an unreadable video or background image
// (or one whose size differs from the video's), InvalidOptions for bad options.
ExportSummary ExportEvidence(const std::string& video, const std::string& out_dir,
                             const ExportOptions& options = {});

}  // namespace takeoff::vision
