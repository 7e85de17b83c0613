#pragma once

// `takeoff live` as a library call: a camera (or a file replayed as one)
// tracked frame by frame, each frame's overlay handed out as soon as the
// tracker has made it final, each jump announced once it has landed.
//
//   1. background: an image of the empty scene (background_path), or learned
//      from the stream's first `learn_s` seconds, during which the athlete
//      keeps out of the picture (a live camera cannot look at the whole clip
//      first, as `takeoff analyze` does; a replayed file can, with
//      learn_whole_video); then updated slowly where there is no person
//      (EvidenceOptions::update_rate);
//   2. setup at the first whole, upright silhouette, as in AnalyzeVideo
//      (video_analysis.h): camera from camera.json or estimated, stature given
//      or measured, the clone body's width fitted;
//   3. track::Tracker per frame; a frame is final `lag` frames after it came
//      in (more at the start of a track, while the tracker decides between
//      headings), and only then drawn (report::OverlayRenderer::Draw) and
//      handed to LiveCallbacks::show;
//   4. every `analysis_every_s` the biomechanics (AnalyzePoses) run on the
//      last `window_s` seconds of final frames; a jump whose landing lies
//      `settle_s` or more in the past (or anywhere, when the stream ends) and
//      that was not announced yet is handed to LiveCallbacks::jump.
// Memory is bounded by the window, the tracker's lag and the background
// samples, not by the session's length. Latency, frame to overlay: from the
// moment a frame was captured (decoded; with realtime pacing, its scheduled
// time plus its decoding time, so falling behind shows) to the return of
// `show` for it.

#include <array>
#include <cstdint>
#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "takeoff/body/anthropometry.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/camera_file.h"
#include "takeoff/io/video_source.h"
#include "takeoff/pipeline/pose_analysis.h"
#include "takeoff/report/overlay.h"
#include "takeoff/track/tracker.h"
#include "takeoff/vision/background.h"
#include "takeoff/vision/evidence.h"

namespace takeoff::pipeline {

// The evidence options of a live stream: the background follows slow
// changes of the scene (light, a moved bag) where there is no person.
vision::EvidenceOptions LiveEvidenceOptions();

// What RunLive needs besides the stream.
struct LiveAnalysisOptions {
  std::optional<io::CameraFile> camera;  // camera.json; its pose may be absent
  std::optional<double> stature_m;       // athlete's height; unset: measured or default
  std::optional<double> mass_kg;         // unset: default for the sex, scaled by stature
  Sex sex = Sex::kFemale;
  std::string background_path;  // image of the empty scene; "" = learn it from the first frames
  // Diagnostics: poses that replace the tracker (a synthetic clip's
  // truth.json, or an analysis.json of the same video): frame k's record is
  // the file's frame k, final as soon as frame k is read (no background, no
  // evidence, no tracking, no lag); camera and athlete are the file's. To
  // measure the rest of the live path (window analysis, announcing,
  // logging, drawing) apart from the tracker. Not owned; null = track.
  const io::AnalysisFile* poses = nullptr;
  // A keypoint detector run on every tracked frame before the tracker (the
  // cue term, detector_cue.h); nullptr = none. Not owned.
  track::KeypointSource* keypoints = nullptr;
  double learn_s = 1.0;  // seconds at the start learned as the empty scene, > 0
  // Replays only: learn the background from the whole file first (one pass,
  // as `takeoff analyze` does) instead of from its first seconds, for
  // recordings in which the athlete is in the picture from the start.
  bool learn_whole_video = false;
  bool realtime = false;           // replay a file at its own frame rate (a camera paces itself)
  double window_s = 10.0;          // recent final frames the jump analysis sees, seconds, >= 2
  double analysis_every_s = 0.25;  // how often the window is analysed, seconds, > 0
  double settle_s = 0.5;           // a jump is announced this long after its landing, seconds, >= 0
  vision::BackgroundLearnerOptions background;
  vision::EvidenceOptions evidence = LiveEvidenceOptions();
  track::TrackerOptions tracker;
  PoseAnalysisOptions biomech;
  report::OverlayOptions overlay;
  io::VideoSourceOptions source;
  void Check() const;  // throws InvalidOptions naming the field
};

// One announced jump.
struct LiveJump {
  int number = 0;       // 1-based, in the order announced
  io::JumpRecord jump;  // frames and times of the stream (frame 0 = the first frame read)
  // The analysed window as a takeoff-analysis file holding this jump only:
  // frames renumbered from 0 = stream frame `first_frame`, ready for
  // report::HistoryDb::LogAnalysis.
  io::AnalysisFile analysis;
  int64_t first_frame = 0;
  int64_t announced_at_frame = 0;  // newest final frame when it was announced
};

// Median, 95th percentile and maximum of a latency, milliseconds.
struct LatencyStats {
  int64_t count = 0;
  double median_ms = 0.0;
  double p95_ms = 0.0;
  double max_ms = 0.0;
};

// Quantiles of durations in bounded memory: a histogram of 1 %-wide
// logarithmic bins from 10 µs to 1000 s (each quantile within 0.5 % of the
// exact one, clamped to the exact minimum and maximum; below 10 µs, the
// minimum). Add() allocates nothing.
class LatencyHistogram {
 public:
  // Records one duration, seconds (negative counts as 0).
  void Add(double seconds);
  LatencyStats Stats() const;

 private:
  static constexpr int kBins = 1852;
  std::array<int64_t, kBins> counts_{};
  int64_t count_ = 0;
  double min_s_ = 0.0;
  double max_s_ = 0.0;
};

// What RunLive hands out while it runs.
struct LiveCallbacks {
  // Called once the stream is open, before any frame. May be empty.
  std::function<void(const io::VideoProperties&)> start;
  // Each frame's overlay (report::OverlayRenderer's picture), in frame order,
  // as soon as the frame is final; `overlay` is reused for the next frame.
  // Returns false to stop the session. May be empty.
  std::function<bool(int64_t frame, const cv::Mat& overlay)> show;
  // Each jump, once (see above). May be empty.
  std::function<void(const LiveJump&)> jump;
  // Polled once per frame; true stops the session (Ctrl-C). May be empty.
  std::function<bool()> stop;
};

// What happened, for the user.
struct LiveSummary {
  int64_t frames = 0;           // frames read
  int64_t learning_frames = 0;  // of those, learned as the empty scene
  int64_t tracked_frames = 0;
  int64_t lost_frames = 0;
  int64_t shown_frames = 0;  // overlays handed to show (every frame read, unless stopped early)
  int64_t late_frames =
      0;  // realtime: frames read more than half a frame after their scheduled time
  int num_jumps = 0;
  bool camera_estimated = false;
  bool stature_measured = false;
  bool stopped = false;        // ended by show or stop, not by the stream
  LatencyStats latency;        // frame captured -> overlay shown (includes the tracker's lag)
  LatencyStats processing;     // work per frame read (evidence, tracking, drawing, analysis)
  int tracker_lag_frames = 0;  // the smoothing lag every tracked frame waits
  double fps = 0.0;            // the stream's frame rate
  double elapsed_s = 0.0;
  std::string stream_status;  // the source's StatusMessage()
  std::string message;        // one line
};

// Runs a live session on `spec` (an io::OpenVideo spec: "camera:N", a file,
// an image sequence) until the stream ends, `show` returns false or `stop`
// says so. Throws InputError for a stream that cannot be opened (one line:
// "cannot open camera 99: ...") or a bad background image or camera.json,
// InvalidOptions for bad options. A stream that fails midway ends the
// session normally; stream_status says so.
LiveSummary RunLive(const std::string& spec, const LiveAnalysisOptions& options,
                    const LiveCallbacks& callbacks);

}  // namespace takeoff::pipeline
