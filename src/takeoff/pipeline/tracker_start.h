#pragma once

// What `takeoff analyze` (video_analysis.h) and `takeoff live`
// (live_analysis.h) share once the athlete setup has found the athlete and
// the camera: the tracker built for them, its tracked frames turned into
// records of analysis.json, and the header of the poses file the
// biomechanics read.

#include <cstdint>
#include <memory>
#include <string>

#include "takeoff/body/mass_model.h"
#include "takeoff/body/skeleton.h"
#include "takeoff/geom/camera.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/pipeline/athlete_setup.h"
#include "takeoff/track/pose_scorer.h"
#include "takeoff/track/tracker.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::pipeline {

// The tracker and the body it tracks. The tracker refers to the scorer and
// the scorer to the skeleton, so each lives on the heap and the whole only
// moves. Empty (all null) until StartTracker fills it.
struct StartedTracker {
  Camera camera;                              // the setup's
  std::unique_ptr<Skeleton> skeleton;         // de Leva's proportions at the athlete's stature
  std::unique_ptr<MassModel> masses;          // the athlete's segment masses on `skeleton`
  std::unique_ptr<track::PoseScorer> scorer;  // the clone body, its radii scaled by radius_scale
  std::unique_ptr<track::Tracker> tracker;
  double radius_scale = 1.0;  // the cross-section scale fitted at the start

  // `tracked` as a frame of analysis.json at `fps`: frame, time, status,
  // confidence, and the pose fields when it has a pose (then the tracker
  // must have been started). Phase is left for the biomechanics.
  io::FrameRecord Record(const track::TrackedFrame& tracked, double fps) const;
};

// Builds the tracker for `setup`'s athlete and camera on the frame whose
// `evidence` gave the setup: the clone body's cross-section scale is fitted
// to that frame's silhouette first (track::FitRadiusScale).
StartedTracker StartTracker(const AthleteSetup& setup, const vision::Evidence& evidence, double fps,
                            const track::TrackerOptions& options);

// The header of a poses file for AnalyzePoses: the video (`video`'s file
// name, fps, size, `frames`), the camera and the athlete of `setup`; no frames.
io::AnalysisFile PosesFileHeader(const std::string& video, double fps, int width, int height,
                                 int64_t frames, const AthleteSetup& setup);

}  // namespace takeoff::pipeline
