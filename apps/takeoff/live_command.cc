// `takeoff live`: a camera (--camera N) or a file replayed as one (--video
// FILE, at its own frame rate with --realtime) tracked frame by frame by
// pipeline::RunLive. Shows the overlay in a window (cv::imshow) unless
// --no-window or there is no display, writes it to DIR/live_overlay.mp4 when
// --out is given, announces each jump on stdout as it lands, logs it to the
// history database, and prints the latency from frame to overlay at the end.

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <opencv2/highgui.hpp>
#include <string>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/camera_file.h"
#include "takeoff/io/names.h"
#include "takeoff/io/video_sink.h"
#include "takeoff/pipeline/detector_cue.h"
#include "takeoff/pipeline/live_analysis.h"
#include "takeoff/report/history.h"

namespace takeoff::app {
namespace {

constexpr const char* kLiveOverlayFile = "live_overlay.mp4";
constexpr const char* kWindowName = "takeoff live";

struct LiveFlags {
  int camera = -1;  // device number; -1: not given
  std::string video;
  bool realtime = false;
  bool no_window = false;
  std::string out;
  std::string camera_file;
  std::string background;
  std::string poses;  // diagnostics: poses instead of the tracker
  double learn_s = 1.0;
  bool learn_whole_video = false;
  double athlete_height = 0;  // 0: not given
  double athlete_mass = 0;    // 0: not given
  std::string sex = "female";
  int threads = 0;
  int particles = 0;  // 0: default
  std::string cue = "auto";
  uint64_t seed = 1;
  std::string athlete_name = "athlete";
  std::string db;  // "": report::DefaultHistoryPath()
  bool no_history = false;
};

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void OnInterrupt(int) { g_interrupted = 1; }

// Ctrl-C ends the session cleanly (the overlay file is finished, the summary printed).
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = 0;
    previous_ = std::signal(SIGINT, OnInterrupt);
  }
  ~InterruptGuard() { std::signal(SIGINT, previous_); }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*previous_)(int) = SIG_DFL;
};

// Whether a window can be opened: a display is named and a child process
// can open a window on it (OpenCV's Qt backend aborts the whole process
// when the display named cannot be reached, so the first try is not ours).
bool HaveDisplay() {
  const char* x11 = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((x11 == nullptr || *x11 == '\0') && (wayland == nullptr || *wayland == '\0')) return false;
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
    }
    try {
      cv::namedWindow("takeoff display probe", cv::WINDOW_AUTOSIZE);
      cv::destroyAllWindows();
    } catch (...) {
      _exit(1);
    }
    _exit(0);
  }
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

std::string JumpLine(const pipeline::LiveJump& live) {
  const io::JumpRecord& j = live.jump;
  char line[320];
  std::snprintf(
      line, sizeof(line),
      "jump %d: %s, height %.2f m, take-off %.0f\xC2\xB0, speed %.2f m/s, flight %.2f s "
      "(take-off at %.2f s, frame %lld; told %.2f s after landing)",
      live.number, std::string(io::SkillName(j.skill)).c_str(), j.height_m, j.takeoff_angle_deg,
      j.takeoff_speed_mps, j.flight_time_s, j.takeoff_time_s,
      static_cast<long long>(j.takeoff_frame),
      static_cast<double>(live.announced_at_frame - j.landing_frame) / live.analysis.video.fps);
  std::string text = line;
  if (j.num_lost_flight_frames && *j.num_lost_flight_frames > 0) {
    text += "; rests on " + std::to_string(*j.num_lost_flight_frames) + " lost frame(s)";
  }
  return text;
}

int RunLiveCommand(const LiveFlags& flags, const GlobalFlags& global) {
  if ((flags.camera >= 0) == !flags.video.empty()) {
    throw UsageError("give exactly one of --camera N and --video FILE");
  }
  pipeline::LiveAnalysisOptions options;
  const auto sex = io::ParseSex(flags.sex);
  if (!sex) throw UsageError("--sex: expected female or male, got '" + flags.sex + "'");
  options.sex = *sex == io::Sex::kMale ? Sex::kMale : Sex::kFemale;
  if (flags.athlete_height != 0) options.stature_m = flags.athlete_height;
  if (flags.athlete_mass != 0) options.mass_kg = flags.athlete_mass;
  options.background_path = flags.background;
  options.learn_s = flags.learn_s;
  options.learn_whole_video = flags.learn_whole_video;
  if (flags.learn_whole_video && flags.camera >= 0) {
    throw UsageError("--learn-whole-video is for --video replays, not a camera");
  }
  options.realtime = flags.realtime;
  options.tracker.filter.num_threads = flags.threads;
  options.tracker.filter.seed = flags.seed;
  std::string note;
  std::unique_ptr<pipeline::DetectorCue> detector = pipeline::MakeDetectorCue(flags.cue, &note);
  if (!note.empty()) std::fprintf(stderr, "takeoff live: %s\n", note.c_str());
  options.keypoints = detector.get();
  // With the cue half the particles track as well (as in `takeoff analyze`).
  if (detector) options.tracker.filter.num_particles = 60;
  if (flags.particles != 0) options.tracker.filter.num_particles = flags.particles;
  options.Check();
  if (flags.athlete_name.empty()) throw UsageError("--athlete-name must not be empty");
  if (!flags.camera_file.empty()) options.camera = io::ReadCameraFile(flags.camera_file);
  io::AnalysisFile poses;
  if (!flags.poses.empty()) {
    poses = io::ReadAnalysisFile(flags.poses);
    options.poses = &poses;
  }

  // Opened first, so a bad database fails before the session.
  std::unique_ptr<report::HistoryDb> db;
  if (!flags.no_history) {
    db = std::make_unique<report::HistoryDb>(flags.db.empty() ? report::DefaultHistoryPath()
                                                              : flags.db);
  }
  std::string overlay_path;
  if (!flags.out.empty()) {
    std::error_code error;
    std::filesystem::create_directories(flags.out, error);
    if (error || !std::filesystem::is_directory(flags.out)) {
      throw Error(ExitCode::kFailure,
                  "cannot create folder '" + flags.out + "': " + error.message());
    }
    overlay_path = (std::filesystem::path(flags.out) / kLiveOverlayFile).string();
  }
  const std::string spec =
      flags.camera >= 0 ? "camera:" + std::to_string(flags.camera) : flags.video;

  bool window = !flags.no_window;
  if (window && !HaveDisplay()) {
    window = false;
    if (!global.quiet) std::fprintf(stderr, "takeoff live: no display; running without a window\n");
  }
  std::unique_ptr<io::VideoSink> sink;
  double fps = 30.0;
  pipeline::LiveCallbacks callbacks;
  callbacks.start = [&](const io::VideoProperties& properties) {
    fps = properties.fps;
    // Opened before the first frame, so that its start-up is not a frame's latency.
    if (window) cv::namedWindow(kWindowName, cv::WINDOW_AUTOSIZE);
  };
  callbacks.show = [&](int64_t, const cv::Mat& overlay) {
    if (!overlay_path.empty()) {
      if (!sink)
        sink = std::make_unique<io::VideoSink>(overlay_path, overlay.cols, overlay.rows, fps);
      sink->Write(overlay);
    }
    if (!window) return true;
    try {
      cv::imshow(kWindowName, overlay);
      const int key = cv::waitKey(1);
      return key != 'q' && key != 27;  // q or Esc ends the session
    } catch (const cv::Exception&) {
      window = false;
      if (!global.quiet)
        std::fprintf(stderr, "takeoff live: cannot open a window; running without one\n");
      return true;
    }
  };
  callbacks.jump = [&](const pipeline::LiveJump& live) {
    std::printf("%s\n", JumpLine(live).c_str());
    std::fflush(stdout);
    if (db) {
      report::SessionInfo session;
      session.athlete = flags.athlete_name;
      session.analysed_at_unix_s = static_cast<int64_t>(std::time(nullptr));
      session.clip =
          spec + " (live, frame 0 = stream frame " + std::to_string(live.first_frame) + ")";
      session.outputs_dir = flags.out;
      db->LogAnalysis(session, live.analysis);
    }
  };
  InterruptGuard interrupt;
  callbacks.stop = [] { return g_interrupted != 0; };

  const pipeline::LiveSummary summary = pipeline::RunLive(spec, options, callbacks);
  if (sink) sink->Close();
  if (window) cv::destroyAllWindows();

  std::printf(
      "latency frame to overlay: median %.1f ms, p95 %.1f ms, max %.1f ms over %lld frames "
      "(includes the tracker's %d-frame lag, %.0f ms); processing per frame: median %.1f ms, p95 "
      "%.1f ms\n",
      summary.latency.median_ms, summary.latency.p95_ms, summary.latency.max_ms,
      static_cast<long long>(summary.latency.count), summary.tracker_lag_frames,
      1e3 * summary.tracker_lag_frames / summary.fps, summary.processing.median_ms,
      summary.processing.p95_ms);
  std::fflush(stdout);
  if (!global.quiet) {
    std::string line = "takeoff live: " + summary.message + "; stream " + summary.stream_status;
    if (summary.late_frames > 0)
      line += ", " + std::to_string(summary.late_frames) + " frames behind schedule";
    if (summary.stopped) line += ", stopped";
    if (sink) line += "; wrote " + overlay_path;
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  return 0;
}

}  // namespace

Subcommand AddLiveCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<LiveFlags>();
  CLI::App* app = parent.add_subcommand(
      "live",
      "Track a camera (or replay a video as one), show the overlay, announce and log each jump");
  CLI::Option* camera = app->add_option("--camera", flags->camera, "Camera device number")
                            ->check(CLI::Range(0, 1000));
  CLI::Option* video = app->add_option("--video", flags->video,
                                       "Video file or image sequence, replayed as a camera");
  camera->excludes(video);
  app->add_flag("--realtime", flags->realtime,
                "Replay --video at its own frame rate (default: as fast as it goes)");
  app->add_flag("--no-window", flags->no_window, "No window (headless; also without a display)");
  app->add_option("--out", flags->out, "Folder for live_overlay.mp4 (default: no file)");
  app->add_option("--camera-file", flags->camera_file, "camera.json (intrinsics; pose optional)");
  CLI::Option* background = app->add_option(
      "--background", flags->background,
      "Image of the empty scene (default: learned from the first --learn-s seconds)");
  app->add_option(
      "--poses", flags->poses,
      "Diagnostics: poses (truth.json or analysis.json of the same video) instead of the tracker, "
      "to measure the rest of the live path");
  app->add_option("--learn-s", flags->learn_s,
                  "Seconds at the start learned as the empty scene (default 1)")
      ->check(CLI::Range(0.1, 60.0));
  app->add_flag(
         "--learn-whole-video", flags->learn_whole_video,
         "Replays: learn the empty scene from the whole file first (one pass, as analyze does), "
         "for recordings with the athlete in the picture from the start")
      ->excludes(background);
  app->add_option("--athlete-height", flags->athlete_height,
                  "Standing height, metres (default: measured)")
      ->check(CLI::Range(0.5, 2.5));
  app->add_option("--athlete-mass", flags->athlete_mass,
                  "Body mass, kg (default: from height and sex)")
      ->check(CLI::Range(10.0, 250.0));
  app->add_option("--sex", flags->sex, "female or male (anthropometric tables; default female)");
  app->add_option("--threads", flags->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(0, 256));
  app->add_option("--cue", flags->cue,
                  "Learned keypoint detector inside the tracker: auto (movenet-lightning when installed), "
                  "none, movenet-lightning or movenet-thunder")
      ->check(CLI::IsMember({"auto", "none", "movenet-lightning", "movenet-thunder"}));
  app->add_option("--particles", flags->particles, "Particles per hypothesis (default 60 with a keypoint cue, 120 without)")
      ->check(CLI::Range(8, 100000));
  app->add_option("--seed", flags->seed, "Random seed of the particle filter");
  app->add_option("--athlete-name", flags->athlete_name, "The athlete's name (history)");
  app->add_option(
      "--db", flags->db,
      "History database (default $TAKEOFF_HISTORY_DB or ~/.local/share/takeoff/history.db)");
  app->add_flag("--no-history", flags->no_history, "Do not log the jumps to the history");
  return {app, [flags, &global] { return RunLiveCommand(*flags, global); }};
}

}  // namespace takeoff::app
