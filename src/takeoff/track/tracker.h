#pragma once

// The 3D tracker: frames of evidence in, one pose (or an honest "lost") per
// frame out, each final `lag` frames after it came in.
//
// States. Searching: no athlete yet, or the last one was lost; every frame
// with a whole (not border-cut) person is tried: starting poses upright at
// several headings are fitted (initialise.h) and, if one explains the
// silhouette well enough, the best `hypotheses` headings (front/back and
// left/right look alike in a silhouette) are each tracked by a particle filter
// until `decision_frames` have passed; the hypothesis with the lower summed
// cost wins and its smoothed trajectory is output from the first frame. With
// a detector and a face_weight, each frame's FaceCost (initialise.h: the
// face says which way the athlete faces) of each hypothesis' best pose is
// added to its sum, and the starting poses are ranked with it.
// Tracking: one filter; a frame without a person, or `lost_after` frames in a
// row below `lost_confidence`, ends the track (those frames are "lost", with
// no pose) and the tracker searches again; a single frame below
// `min_confidence` is lost on its own.
//
// Memory is bounded by the lag and the decision window, not the video length.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <vector>

#include "takeoff/io/analysis_file.h"
#include "takeoff/track/particle_filter.h"

namespace takeoff::track {

// Tracker settings.
struct TrackerOptions {
  ParticleFilterOptions filter;
  ScoringOptions scoring;
  LocalFitOptions start_fit = {12, 1e-3, 0.004, 0.01};  // fitting the starting poses
  int num_headings = 8;           // starting headings tried, >= 1
  int hypotheses = 2;             // headings tracked until the decision, >= 1
  double decision_s = 0.6;        // how long they run before the decision, seconds, >= 0
  double start_confidence = 0.6;  // a starting pose must reach this, (0, 1]
  double lost_confidence = 0.35;  // below this a frame counts towards losing the track, [0, 1)
  int lost_after = 4;             // consecutive such frames that end it, >= 1
  double min_confidence = 0.15;   // a frame below this is lost on its own, [0, lost_confidence]
  int min_height_px = 20;         // smaller silhouettes are no athlete, >= 1
  // Weight of the detector's face (FaceCost, initialise.h) in ranking the
  // starting poses and deciding between the hypotheses, >= 0; 1 weighs each
  // face reading as one cue joint. Off: at 1 it measured no gain on the
  // synthetic sets, whose heads have no eyes or nose (docs/tracking.md).
  double face_weight = 0;
  void Check() const;             // throws InvalidOptions naming the field
};

// One output frame.
struct TrackedFrame {
  int64_t frame = 0;
  io::FrameStatus status = io::FrameStatus::kInitialising;
  double confidence = 0;        // 0..1
  std::optional<Pose> pose;     // present only when tracked
};

// Confidence of a fit: the geometric mean of the share of the model inside
// the silhouette and the share of the silhouette covered by the model.
double ConfidenceOf(const FitQuality& quality);

class Tracker {
 public:
  // `scorer` must outlive the tracker.
  Tracker(const PoseScorer& scorer, double fps, const TrackerOptions& options);

  // Tracks one frame (frames strictly increasing) and appends the frames
  // that became final to `finished`, in frame order. `keypoints`, when
  // given, is a detector's view of the same frame (the cue term).
  void Push(int64_t frame, const vision::Evidence& evidence, std::vector<TrackedFrame>* finished,
            const KeypointEvidence* keypoints = nullptr);
  // Appends every frame still pending.
  void Finish(std::vector<TrackedFrame>* finished);

  // Where the athlete's body is expected in the next frame: the image box of
  // the best pose of the last frame, grown by `margin` of its size on every
  // side (the motion of a frame or two). Empty while no athlete is tracked.
  cv::Rect ExpectedBox(double margin = 0.25) const;

 private:
  enum class Mode { kSearching, kDeciding, kTracking };
  struct Pending {
    int64_t frame = 0;
    int64_t step = 0;  // the filter step that filtered it
  };

  bool TryStart(int64_t frame, const vision::Evidence& evidence, const KeypointEvidence* keypoints);
  void EmitFiltered(bool all, std::vector<TrackedFrame>* finished);
  void EndTrack(int lost_tail, std::vector<TrackedFrame>* finished);
  // Adds each hypothesis' weighted FaceCost of this frame to face_cost_.
  void AddFaceCosts(const KeypointEvidence* keypoints);
  // Keeps the hypothesis of the least summed cost plus face cost (the first of equals).
  void Decide();

  const PoseScorer& scorer_;
  TrackerOptions options_;
  double fps_;
  int decision_frames_ = 0;
  Mode mode_ = Mode::kSearching;
  std::vector<std::unique_ptr<ParticleFilter>> filters_;  // hypotheses; [0] once decided
  std::vector<double> face_cost_;                          // per hypothesis, summed while deciding
  std::deque<Pending> pending_;
  FrameTarget target_;
  int low_streak_ = 0;
};

}  // namespace takeoff::track
