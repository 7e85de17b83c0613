#include "takeoff/pipeline/live_analysis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <thread>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/pipeline/athlete_setup.h"
#include "takeoff/pipeline/detector_cue.h"
#include "takeoff/pipeline/tracker_start.h"
#include "takeoff/track/camera_setup.h"
#include "takeoff/vision/export.h"

namespace takeoff::pipeline {

vision::EvidenceOptions LiveEvidenceOptions() {
  vision::EvidenceOptions options;
  options.update_rate = 0.02f;  // about 50 frames (under 2 s at 30 fps) to follow a change
  return options;
}

void LiveAnalysisOptions::Check() const {
  if (stature_m)
    CheckOption(*stature_m >= 0.5 && *stature_m <= 2.5, "athlete-height", *stature_m,
                "must be in [0.5, 2.5] m");
  if (mass_kg)
    CheckOption(*mass_kg >= 10 && *mass_kg <= 250, "athlete-mass", *mass_kg,
                "must be in [10, 250] kg");
  CheckOption(std::isfinite(learn_s) && learn_s > 0 && learn_s <= 60, "learn_s", learn_s,
              "0 < learn_s <= 60");
  CheckOption(std::isfinite(window_s) && window_s >= 2 && window_s <= 600, "window_s", window_s,
              "2 <= window_s <= 600");
  CheckOption(
      std::isfinite(analysis_every_s) && analysis_every_s > 0 && analysis_every_s <= window_s / 2,
      "analysis_every_s", analysis_every_s, "0 < analysis_every_s <= window_s / 2");
  CheckOption(std::isfinite(settle_s) && settle_s >= 0 && settle_s <= window_s / 2, "settle_s",
              settle_s, "0 <= settle_s <= window_s / 2");
  background.Check();
  evidence.Check();
  tracker.Check();
  biomech.Check();
  overlay.Check();
  source.Check();
}

// ---------------------------------------------------------------------------
// LatencyHistogram

namespace {

constexpr double kHistogramLowS = 1e-5;   // lower edge of bin 0
constexpr double kHistogramRatio = 1.01;  // bin width ratio

}  // namespace

void LatencyHistogram::Add(double seconds) {
  seconds = std::isfinite(seconds) ? std::max(seconds, 0.0) : 0.0;
  int bin = 0;
  if (seconds > kHistogramLowS) {
    bin = static_cast<int>(std::log(seconds / kHistogramLowS) / std::log(kHistogramRatio));
    bin = std::clamp(bin, 0, kBins - 1);
  }
  ++counts_[static_cast<size_t>(bin)];
  if (count_ == 0 || seconds < min_s_) min_s_ = seconds;
  if (count_ == 0 || seconds > max_s_) max_s_ = seconds;
  ++count_;
}

LatencyStats LatencyHistogram::Stats() const {
  LatencyStats stats;
  stats.count = count_;
  if (count_ == 0) return stats;
  const auto quantile = [this](double q) {
    // The smallest bin whose cumulative count reaches rank ceil(q * count).
    const int64_t rank = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(q * count_)));
    int64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += counts_[static_cast<size_t>(i)];
      if (seen >= rank) {
        if (i == 0) return min_s_;  // below 10 us: the smallest value stands for them
        const double centre = kHistogramLowS * std::pow(kHistogramRatio, i + 0.5);
        return std::clamp(centre, min_s_, max_s_);
      }
    }
    return max_s_;
  };
  stats.median_ms = 1e3 * quantile(0.5);
  stats.p95_ms = 1e3 * quantile(0.95);
  stats.max_ms = 1e3 * max_s_;
  return stats;
}

// ---------------------------------------------------------------------------
// RunLive

namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// A frame read but not drawn yet (the tracker holds it until it is final).
struct HeldFrame {
  int64_t frame = -1;
  cv::Mat image;
  Clock::time_point captured;
};

// One live session; RunLive's state.
class LiveSession {
 public:
  LiveSession(const std::string& spec, const LiveAnalysisOptions& options,
              const LiveCallbacks& callbacks)
      : spec_(spec), options_(options), callbacks_(callbacks) {}

  LiveSummary Run();

 private:
  void Learn(const cv::Mat& image);
  void UsePosesFile();
  void ShowGivenPose(int64_t frame);
  void StartTracker();
  // Makes the frames in finished_ final: record, window, overlay, show.
  void Emit();
  void Show(const io::FrameRecord& record, const char* caption);
  void AnalyseWindow(bool final);
  HeldFrame& Held(int64_t frame) { return held_[static_cast<size_t>(frame % held_.size())]; }

  const std::string spec_;
  const LiveAnalysisOptions& options_;
  const LiveCallbacks& callbacks_;
  LiveSummary summary_;

  std::unique_ptr<io::VideoSource> source_;
  double fps_ = 30.0;
  int width_ = 0;
  int height_ = 0;

  int64_t learn_frames_ = 0;
  std::unique_ptr<vision::BackgroundLearner> learner_;
  std::unique_ptr<vision::EvidenceExtractor> extractor_;
  vision::Evidence evidence_;
  track::KeypointEvidence keypoints_;

  std::optional<AthleteSetup> setup_;
  StartedTracker started_;
  std::vector<track::TrackedFrame> finished_;
  std::vector<const io::FrameRecord*> given_;  // options_.poses' frames by frame number

  std::vector<HeldFrame> held_;  // ring, indexed by frame number
  std::unique_ptr<report::OverlayRenderer> renderer_;
  cv::Mat overlay_;

  std::deque<io::FrameRecord> window_;
  size_t window_frames_ = 0;
  int64_t analysis_every_ = 1;
  int64_t settle_frames_ = 0;
  int64_t last_analysed_ = -1;               // newest final frame at the last analysis
  int64_t last_landing_ = -1;                // stream frame of the last announced landing
  std::optional<io::JumpRecord> last_jump_;  // shown in the overlay until the next one
  bool stop_ = false;

  LatencyHistogram latency_;
  LatencyHistogram processing_;
};

void LiveSession::Learn(const cv::Mat& image) {
  learner_->Add(image);
  if (learner_->samples() > 0 && summary_.frames >= learn_frames_) {
    extractor_ = std::make_unique<vision::EvidenceExtractor>(learner_->Learn(), options_.evidence);
    learner_.reset();
  }
}

void LiveSession::StartTracker() {
  started_ = pipeline::StartTracker(*setup_, evidence_, fps_, options_.tracker);
  renderer_ = std::make_unique<report::OverlayRenderer>(setup_->camera, width_, height_, fps_,
                                                        options_.overlay);
}

void LiveSession::UsePosesFile() {
  const io::AnalysisFile& file = *options_.poses;
  if (!file.camera.pose) throw InputError("the poses file has no camera pose");
  AthleteSetup setup;
  setup.camera = track::CameraOf(file.camera);
  setup.camera_file = file.camera;
  setup.athlete = Athlete::Default(file.athlete.sex == io::Sex::kMale ? Sex::kMale : Sex::kFemale);
  setup.athlete.stature = file.athlete.height_m;
  setup.athlete.mass = file.athlete.mass_kg;
  setup_ = setup;
  for (const io::FrameRecord& r : file.frames) {
    if (r.frame < 0 || r.frame > 10'000'000)
      throw InputError("the poses file has frame " + std::to_string(r.frame));
    if (static_cast<size_t>(r.frame) >= given_.size())
      given_.resize(static_cast<size_t>(r.frame) + 1, nullptr);
    given_[static_cast<size_t>(r.frame)] = &r;
  }
  renderer_ = std::make_unique<report::OverlayRenderer>(setup_->camera, width_, height_, fps_,
                                                        options_.overlay);
}

void LiveSession::ShowGivenPose(int64_t frame) {
  io::FrameRecord r;
  if (frame < static_cast<int64_t>(given_.size()) &&
      given_[static_cast<size_t>(frame)] != nullptr) {
    r = *given_[static_cast<size_t>(frame)];
  } else {
    r.status = io::FrameStatus::kLost;  // the file has no pose for it
  }
  r.frame = frame;
  r.time_s = frame / fps_;
  r.phase = io::Phase::kOther;  // known only once the window is analysed, as when tracking
  summary_.tracked_frames += r.status == io::FrameStatus::kTracked;
  summary_.lost_frames += r.status == io::FrameStatus::kLost;
  Show(r, nullptr);
  window_.push_back(std::move(r));
  while (window_.size() > window_frames_) window_.pop_front();
}

void LiveSession::Show(const io::FrameRecord& record, const char* caption) {
  HeldFrame& held = Held(record.frame);
  if (held.frame != record.frame) {
    throw LogicError("live: frame " + std::to_string(record.frame) +
                     " is no longer held (ring of " + std::to_string(held_.size()) +
                     " frames too short for the tracker's delay)");
  }
  const io::JumpRecord* jump = last_jump_ ? &*last_jump_ : nullptr;
  renderer_->Draw(record.frame, held.image, &record, jump, summary_.num_jumps, &overlay_);
  if (caption != nullptr) {
    const double size = overlay_.rows / 480.0;
    cv::putText(overlay_, caption,
                cv::Point(static_cast<int>(12 * size), overlay_.rows - static_cast<int>(14 * size)),
                cv::FONT_HERSHEY_SIMPLEX, 0.6 * size, cv::Scalar(0, 220, 255),
                std::max(1, static_cast<int>(std::lround(1.5 * size))), cv::LINE_AA);
  }
  if (callbacks_.show && !callbacks_.show(record.frame, overlay_)) stop_ = true;
  latency_.Add(Seconds(Clock::now() - held.captured));
  ++summary_.shown_frames;
}

void LiveSession::Emit() {
  for (const track::TrackedFrame& t : finished_) {
    io::FrameRecord r = started_.Record(t, fps_);
    summary_.tracked_frames += r.status == io::FrameStatus::kTracked;
    summary_.lost_frames += r.status == io::FrameStatus::kLost;
    Show(r, started_.tracker ? nullptr
                             : (r.status == io::FrameStatus::kLost ? "no athlete in the picture"
                                                                   : "looking for the athlete"));
    window_.push_back(std::move(r));
    while (window_.size() > window_frames_) window_.pop_front();
  }
  finished_.clear();
}

void LiveSession::AnalyseWindow(bool final) {
  if (window_.empty() || !setup_) return;
  const int64_t newest = window_.back().frame;
  if (!final && newest - last_analysed_ < analysis_every_) return;
  last_analysed_ = newest;
  int tracked = 0;
  for (const io::FrameRecord& r : window_) tracked += r.status == io::FrameStatus::kTracked;
  if (tracked < 3) return;

  const int64_t first = window_.front().frame;
  io::AnalysisFile poses = PosesFileHeader(spec_, fps_, width_, height_, newest - first + 1, *setup_);
  poses.frames.assign(window_.begin(), window_.end());
  for (io::FrameRecord& r : poses.frames) {
    r.frame -= first;
    r.time_s = r.frame / fps_;
  }
  PoseAnalysis analysis = AnalyzePoses(poses, options_.biomech);
  analysis.analysis.format = io::AnalysisFormat::kAnalysis;
  // A take-off this close to the window's start may have lost its approach.
  const int64_t margin = first == 0 ? 0 : static_cast<int64_t>(std::lround(fps_));
  const double shift_s = first / fps_;
  for (const io::JumpRecord& jump : analysis.analysis.jumps) {
    if (jump.takeoff_frame + first <= last_landing_) continue;  // announced already
    if (jump.takeoff_frame < margin) continue;                  // cut by the window
    if (!final && jump.landing_frame + settle_frames_ > newest - first) continue;  // not settled
    LiveJump live;
    live.number = ++summary_.num_jumps;
    live.first_frame = first;
    live.announced_at_frame = newest;
    live.analysis = analysis.analysis;
    live.analysis.jumps = {jump};
    live.jump = jump;
    live.jump.start_frame += first;
    live.jump.takeoff_frame += first;
    live.jump.landing_frame += first;
    live.jump.end_frame += first;
    live.jump.takeoff_time_s += shift_s;
    live.jump.landing_time_s += shift_s;
    last_landing_ = live.jump.landing_frame;
    last_jump_ = live.jump;
    if (callbacks_.jump) callbacks_.jump(live);
  }
}

LiveSummary LiveSession::Run() {
  options_.Check();
  const auto start = Clock::now();
  source_ = io::OpenVideo(spec_, options_.source);
  const io::VideoProperties& properties = source_->properties();
  fps_ = properties.fps;
  width_ = properties.width;
  height_ = properties.height;
  if (callbacks_.start) callbacks_.start(properties);
  if (options_.camera &&
      (options_.camera->image_width != width_ || options_.camera->image_height != height_)) {
    throw InputError("camera.json is for " + std::to_string(options_.camera->image_width) + "x" +
                     std::to_string(options_.camera->image_height) + " images but the stream is " +
                     std::to_string(width_) + "x" + std::to_string(height_));
  }
  if (options_.poses != nullptr) {
    // Diagnostics: the file's poses instead of the tracker (see the header).
  } else if (options_.learn_whole_video) {
    if (properties.kind == "camera") {
      throw UsageError("a camera cannot be learned whole: learn_whole_video is for replayed files");
    }
    std::unique_ptr<io::VideoSource> pass = io::OpenVideo(spec_, options_.source);
    vision::BackgroundLearner learner(options_.background);
    cv::Mat image;
    while (pass->Read(&image, nullptr)) learner.Add(image);
    extractor_ = std::make_unique<vision::EvidenceExtractor>(learner.Learn(), options_.evidence);
  } else if (!options_.background_path.empty()) {
    extractor_ = std::make_unique<vision::EvidenceExtractor>(
        vision::LoadBackgroundImage(options_.background_path, cv::Size(width_, height_)),
        options_.evidence);
  } else {
    learner_ = std::make_unique<vision::BackgroundLearner>(options_.background);
    learn_frames_ = std::max<int64_t>(3, std::lround(options_.learn_s * fps_));
  }
  // Until the camera is known, frames are drawn through a stand-in one (they carry no pose).
  renderer_ = std::make_unique<report::OverlayRenderer>(
      Camera(track::DefaultIntrinsics(width_, height_), CameraPose{}), width_, height_, fps_,
      options_.overlay);
  const int decision_frames = static_cast<int>(std::lround(options_.tracker.decision_s * fps_));
  held_.resize(static_cast<size_t>(decision_frames + options_.tracker.filter.lag +
                                   options_.tracker.lost_after + 16));
  window_frames_ = static_cast<size_t>(std::lround(options_.window_s * fps_));
  analysis_every_ = std::max<int64_t>(1, std::lround(options_.analysis_every_s * fps_));
  settle_frames_ = std::lround(options_.settle_s * fps_);
  finished_.reserve(held_.size());
  if (options_.poses != nullptr) UsePosesFile();
  summary_.fps = fps_;
  summary_.tracker_lag_frames = options_.poses != nullptr ? 0 : options_.tracker.filter.lag;

  const bool paced = options_.realtime && properties.kind != "camera";
  const auto schedule_start = Clock::now();
  int64_t next = 0;  // frames read so far
  while (!stop_) {
    if (callbacks_.stop && callbacks_.stop()) {
      stop_ = true;
      break;
    }
    const auto due = schedule_start + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(next / fps_));
    if (paced) std::this_thread::sleep_until(due);
    HeldFrame& held = Held(next);
    const auto read_start = Clock::now();
    io::FrameStamp stamp;
    if (!source_->Read(&held.image, &stamp)) break;
    const auto read_end = Clock::now();
    held.frame = stamp.index;
    // Behind schedule, the frame was captured at its due time and waited.
    held.captured = paced && read_start > due ? due + (read_end - read_start) : read_end;
    if (paced && Seconds(read_start - due) > 0.5 / fps_) ++summary_.late_frames;
    next = stamp.index + 1;
    ++summary_.frames;

    if (options_.poses != nullptr) {
      ShowGivenPose(stamp.index);
      AnalyseWindow(false);
    } else if (learner_) {
      Learn(held.image);
      ++summary_.learning_frames;
      io::FrameRecord r;
      r.frame = stamp.index;
      r.time_s = stamp.index / fps_;
      r.status = io::FrameStatus::kInitialising;
      Show(r, "learning the empty scene: keep out of the picture");
      window_.push_back(std::move(r));
      while (window_.size() > window_frames_) window_.pop_front();
    } else {
      extractor_->Compute(held.image, &evidence_);
      // The detector runs before the setup, which reads it for the stature.
      const bool detected =
          options_.keypoints != nullptr && (started_.tracker || !evidence_.status.no_person) &&
          options_.keypoints->Detect(stamp.index, held.image, CueHint(evidence_, started_.tracker.get()), &keypoints_);
      if (!started_.tracker) {
        setup_ = AthleteSetupFrom(evidence_, {options_.camera, options_.stature_m, options_.mass_kg, options_.sex,
                                              options_.tracker.min_height_px, cv::Size(width_, height_)},
                                  detected ? &keypoints_ : nullptr);
        if (setup_) StartTracker();
      }
      if (started_.tracker) {
        started_.tracker->Push(stamp.index, evidence_, &finished_, detected ? &keypoints_ : nullptr);
      } else {
        track::TrackedFrame t;
        t.frame = stamp.index;
        t.status =
            evidence_.status.no_person ? io::FrameStatus::kLost : io::FrameStatus::kInitialising;
        finished_.push_back(t);
      }
      Emit();
      AnalyseWindow(false);
    }
    processing_.Add(Seconds(Clock::now() - read_end));
  }
  if (started_.tracker) {
    started_.tracker->Finish(&finished_);
    Emit();
  }
  AnalyseWindow(true);

  summary_.stopped = stop_;
  summary_.camera_estimated = setup_ && setup_->camera_estimated;
  summary_.stature_measured = setup_ && setup_->stature_measured;
  summary_.latency = latency_.Stats();
  summary_.processing = processing_.Stats();
  summary_.stream_status = source_->StatusMessage();
  summary_.elapsed_s = Seconds(Clock::now() - start);
  char line[320];
  std::snprintf(
      line, sizeof(line),
      "%lld frames (%lld learning the scene), %lld tracked, %lld lost, %d jump(s); %.1f "
      "frames/s%s%s%s",
      static_cast<long long>(summary_.frames), static_cast<long long>(summary_.learning_frames),
      static_cast<long long>(summary_.tracked_frames), static_cast<long long>(summary_.lost_frames),
      summary_.num_jumps, summary_.frames / std::max(summary_.elapsed_s, 1e-9),
      summary_.camera_estimated ? "; camera pose estimated" : "",
      summary_.stature_measured ? "; stature measured" : "",
      !setup_ ? "; no athlete found (was the scene empty while it was learned?)" : "");
  summary_.message = line;
  return summary_;
}

}  // namespace

LiveSummary RunLive(const std::string& spec, const LiveAnalysisOptions& options,
                    const LiveCallbacks& callbacks) {
  LiveSession session(spec, options, callbacks);
  return session.Run();
}

}  // namespace takeoff::pipeline
