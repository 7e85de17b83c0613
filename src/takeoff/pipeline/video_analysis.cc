#include "takeoff/pipeline/video_analysis.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <memory>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "takeoff/core/error.h"
#include "takeoff/core/progress.h"
#include "takeoff/io/video_source.h"
#include "takeoff/pipeline/athlete_setup.h"
#include "takeoff/pipeline/detection_ahead.h"
#include "takeoff/pipeline/detector_cue.h"
#include "takeoff/pipeline/tracker_start.h"
#include "takeoff/vision/export.h"

namespace takeoff::pipeline {

void VideoAnalysisOptions::Check() const {
  if (stature_m) CheckOption(*stature_m >= 0.5 && *stature_m <= 2.5, "athlete-height", *stature_m, "must be in [0.5, 2.5] m");
  if (mass_kg) CheckOption(*mass_kg >= 10 && *mass_kg <= 250, "athlete-mass", *mass_kg, "must be in [10, 250] kg");
  background.Check();
  evidence.Check();
  tracker.Check();
  biomech.Check();
}

namespace {

using Clock = std::chrono::steady_clock;

// Frame records reserved at most up front (a longer video regrows the vector).
constexpr int64_t kMaxReservedFrames = 1'000'000;

// Hands the pages freed by the tracking pass back to the system. The tracker's
// worker threads allocate from arenas of their own, which glibc neither
// reuses for the main thread nor returns by itself, so without this they stay
// resident under the whole-video passes that follow.
void ReleaseFreedMemory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

vision::BackgroundModel Background(const std::string& video, const VideoAnalysisOptions& options,
                                   const io::VideoProperties& properties) {
  const cv::Size size(properties.width, properties.height);
  if (!options.background_path.empty()) return vision::LoadBackgroundImage(options.background_path, size);
  std::unique_ptr<io::VideoSource> source = io::OpenVideo(video);
  vision::BackgroundLearner learner(options.background);
  ProgressBar bar("background", properties.frame_count, options.progress);
  cv::Mat frame;
  while (source->Read(&frame, nullptr)) {
    learner.Add(frame);
    bar.Update(source->frames_read());
  }
  bar.Finish();
  return learner.Learn();
}

// Replaces the silhouette of `evidence` by silhouettes_dir/NNNN.png and
// recomputes what depends on it (distance transform, box, presence).
void UseGivenSilhouette(const std::string& dir, int64_t frame, vision::Evidence* evidence) {
  char name[32];
  std::snprintf(name, sizeof(name), "/%04lld.png", static_cast<long long>(frame));
  const cv::Mat mask = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
  if (mask.empty() || mask.size() != evidence->silhouette.size()) {
    throw InputError("silhouette '" + dir + name + "' is missing or not the video's size");
  }
  vision::ReplaceSilhouette(mask, evidence);
}

// What the tracking pass leaves for the whole-video passes: the frame
// records and the athlete setup, nothing of the images.
struct TrackingPass {
  io::VideoProperties properties;
  std::vector<io::FrameRecord> records;
  std::optional<AthleteSetup> setup;
  double tracking_s = 0;
};

// Learns the background, then tracks every frame. Everything that holds
// images (background model, evidence, the detector's slots, the tracker and
// its lag) lives and dies in here, so none of it is held while the
// whole-video passes after it run.
TrackingPass Track(const std::string& video, const VideoAnalysisOptions& options) {
  std::unique_ptr<io::VideoSource> source = io::OpenVideo(video);
  const io::VideoProperties properties = source->properties();
  if (options.camera && (options.camera->image_width != properties.width ||
                         options.camera->image_height != properties.height)) {
    throw InputError("camera.json is for " + std::to_string(options.camera->image_width) + "x" +
                     std::to_string(options.camera->image_height) + " images but the video is " +
                     std::to_string(properties.width) + "x" + std::to_string(properties.height));
  }
  const vision::BackgroundModel background = Background(video, options, properties);

  const auto tracking_start = Clock::now();
  vision::EvidenceExtractor extractor(background, options.evidence);
  TrackingPass pass;
  pass.properties = properties;
  std::optional<AthleteSetup>& setup = pass.setup;
  StartedTracker started;
  const std::unique_ptr<track::Tracker>& tracker = started.tracker;
  std::vector<track::TrackedFrame> finished;
  std::vector<io::FrameRecord>& records = pass.records;
  // One record per frame, kept to the end: reserved once when the container
  // knows its length (a wrong count only costs a regrowth), so the vector does
  // not double (and briefly hold two copies) as it grows.
  if (properties.frame_count > 0) {
    records.reserve(static_cast<size_t>(std::min<int64_t>(properties.frame_count + 1, kMaxReservedFrames)));
  }
  const double fps = properties.fps;
  auto record = [&](const track::TrackedFrame& t) { records.push_back(started.Record(t, fps)); };

  // Two frames in flight: frame t is tracked while the keypoint detector (if
  // any) works on frame t + 1, whose evidence is already computed.
  ProgressBar bar("tracking", properties.frame_count, options.progress);
  struct Slot {
    cv::Mat frame;
    io::FrameStamp stamp;
    vision::Evidence evidence;
    track::KeypointEvidence keypoints;
    bool detected = false;
  };
  std::array<Slot, 2> slots;
  const AthleteSetupInput setup_input{options.camera,  options.stature_m, options.mass_kg, options.sex,
                                      options.tracker.min_height_px, cv::Size(properties.width, properties.height)};
  std::optional<DetectionAhead> ahead;
  if (options.keypoints != nullptr) ahead.emplace(options.keypoints);
  // Reads and prepares the next frame into `slot`; false at the end.
  auto read = [&](Slot* slot) {
    if (!source->Read(&slot->frame, &slot->stamp)) return false;
    extractor.Compute(slot->frame, &slot->evidence);
    if (!options.silhouettes_dir.empty()) {
      UseGivenSilhouette(options.silhouettes_dir, slot->stamp.index, &slot->evidence);
    }
    return true;
  };
  auto hint = [&](const Slot& slot) { return CueHint(slot.evidence, tracker.get()); };
  bool have = read(&slots[0]);
  if (have && ahead) ahead->Start(slots[0].stamp.index, &slots[0].frame, hint(slots[0]), &slots[0].keypoints);
  for (int current = 0; have; current = 1 - current) {
    Slot& slot = slots[current];
    if (ahead) slot.detected = ahead->Wait();
    Slot& next = slots[1 - current];
    const bool have_next = read(&next);
    if (!tracker) setup = AthleteSetupFrom(slot.evidence, setup_input, slot.detected ? &slot.keypoints : nullptr);
    if (setup && !tracker) started = StartTracker(*setup, slot.evidence, fps, options.tracker);
    // The detector's view of the next frame, while this one is tracked.
    if (have_next && ahead) ahead->Start(next.stamp.index, &next.frame, hint(next), &next.keypoints);
    if (tracker) {
      finished.clear();
      tracker->Push(slot.stamp.index, slot.evidence, &finished, slot.detected ? &slot.keypoints : nullptr);
      for (const track::TrackedFrame& t : finished) record(t);
    } else {
      track::TrackedFrame t;
      t.frame = slot.stamp.index;
      t.status = slot.evidence.status.no_person ? io::FrameStatus::kLost : io::FrameStatus::kInitialising;
      record(t);
    }
    bar.Update(slot.stamp.index + 1);
    have = have_next;
  }
  if (ahead) ahead->Wait();
  if (tracker) {
    finished.clear();
    tracker->Finish(&finished);
    for (const track::TrackedFrame& t : finished) record(t);
  }
  bar.Finish();
  pass.tracking_s = Seconds(tracking_start);
  if (source->status() == io::StreamStatus::kFailed) {
    throw InputError(video + ": the video stopped delivering frames after frame " +
                     std::to_string(records.size()));
  }
  return pass;
}

}  // namespace

VideoAnalysis AnalyzeVideo(const std::string& video, const VideoAnalysisOptions& options) {
  options.Check();
  const auto start = Clock::now();
  TrackingPass pass = Track(video, options);
  ReleaseFreedMemory();
  std::vector<io::FrameRecord>& records = pass.records;
  const std::optional<AthleteSetup>& setup = pass.setup;
  const double tracking_s = pass.tracking_s;
  const io::VideoProperties& properties = pass.properties;
  const double fps = properties.fps;

  VideoAnalysis result;
  VideoAnalysisSummary& summary = result.summary;
  summary.frames = static_cast<int64_t>(records.size());
  for (const io::FrameRecord& r : records) {
    summary.tracked_frames += r.status == io::FrameStatus::kTracked;
    summary.lost_frames += r.status == io::FrameStatus::kLost;
  }
  if (!setup || summary.tracked_frames == 0) {
    throw InputError(video + ": no athlete found in " + std::to_string(summary.frames) +
                     " frames (no whole, upright person the tracker could fit)");
  }
  io::AnalysisFile poses =
      PosesFileHeader(video, fps, properties.width, properties.height, summary.frames, *setup);
  poses.frames = std::move(records);
  PoseAnalysis analysis = AnalyzePoses(std::move(poses), options.biomech);
  result.analysis = std::move(analysis.analysis);
  // AnalyzePoses keeps every frame's status and confidence; the format is the analysis's.
  result.analysis.format = io::AnalysisFormat::kAnalysis;
  summary.num_jumps = static_cast<int>(result.analysis.jumps.size());
  summary.camera_estimated = setup->camera_estimated;
  summary.stature_measured = setup->stature_measured;
  summary.tracking_s = tracking_s;
  summary.elapsed_s = Seconds(start);
  char line[256];
  std::snprintf(line, sizeof(line),
                "%lld frames, %lld tracked, %lld lost, %d jump(s); tracking %.1f frames/s%s%s",
                static_cast<long long>(summary.frames), static_cast<long long>(summary.tracked_frames),
                static_cast<long long>(summary.lost_frames), summary.num_jumps,
                summary.frames / std::max(tracking_s, 1e-9),
                summary.camera_estimated ? "; camera pose estimated" : "",
                summary.stature_measured ? "; stature measured" : "");
  summary.message = line;
  return result;
}

}  // namespace takeoff::pipeline
