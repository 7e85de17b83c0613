// `takeoff analyze`: video in, analysis.json and the coach's outputs out
// (docs/tracking.md, docs/report.md). Maps the flags to
// pipeline::VideoAnalysisOptions, runs pipeline::AnalyzeVideo, writes
// DIR/analysis.json atomically, then report::WriteCoachOutputs (overlay.mp4,
// report.html, frames.csv, keypoints.trc, skeleton.bvh, history log).

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/camera_file.h"
#include "takeoff/io/names.h"
#include "takeoff/core/progress.h"
#include "takeoff/pipeline/detector_cue.h"
#include "takeoff/pipeline/keypoint_file_source.h"
#include "takeoff/pipeline/video_analysis.h"
#include "takeoff/report/coach_outputs.h"
#include "takeoff/report/history.h"

namespace takeoff::app {
namespace {

struct AnalyzeFlags {
  std::string video;
  std::string out;
  std::string camera;
  std::string background;
  std::string silhouettes;
  std::string keypoints_file;
  std::string cue = "auto";
  double cue_weight = -1;     // -1: default
  double region_weight = 0;   // 0: no region term
  double face_weight = 0;     // 0: the detector's face does not judge the start
  double athlete_height = 0;  // 0: not given
  double athlete_mass = 0;    // 0: not given
  std::string sex = "female";
  int threads = 0;
  int particles = 0;  // 0: default
  int layers = -1;    // -1: default
  uint64_t seed = 1;
  std::string athlete_name = "athlete";
  std::string db;  // "": report::DefaultHistoryPath()
  bool no_history = false;
  bool no_report = false;
};

int RunAnalyze(const AnalyzeFlags& flags, const GlobalFlags& global) {
  pipeline::VideoAnalysisOptions options;
  const auto sex = io::ParseSex(flags.sex);
  if (!sex) throw UsageError("--sex: expected female or male, got '" + flags.sex + "'");
  options.sex = *sex == io::Sex::kMale ? Sex::kMale : Sex::kFemale;
  if (flags.athlete_height != 0) options.stature_m = flags.athlete_height;
  if (flags.athlete_mass != 0) options.mass_kg = flags.athlete_mass;
  if (!flags.camera.empty()) options.camera = io::ReadCameraFile(flags.camera);
  options.background_path = flags.background;
  options.silhouettes_dir = flags.silhouettes;
  std::unique_ptr<pipeline::KeypointFileSource> keypoint_file;
  if (!flags.keypoints_file.empty() && flags.cue != "auto" && flags.cue != "none") {
    throw UsageError("--cue and --keypoints-file exclude each other");
  }
  if (!flags.keypoints_file.empty()) {
    keypoint_file = std::make_unique<pipeline::KeypointFileSource>(flags.keypoints_file);
    options.keypoints = keypoint_file.get();
  }
  std::unique_ptr<pipeline::DetectorCue> detector;
  if (!keypoint_file) {
    std::string note;
    detector = pipeline::MakeDetectorCue(flags.cue, &note);
    if (!note.empty() && !global.quiet) std::fprintf(stderr, "takeoff analyze: %s\n", note.c_str());
    options.keypoints = detector.get();
  }
  // The cue narrows the search: half the particles track as well
  // (bench/track_accuracy.sh prints the trade-off) at two thirds of the CPU.
  if (flags.particles == 0 && options.keypoints != nullptr) options.tracker.filter.num_particles = 60;
  if (flags.cue_weight >= 0) options.tracker.scoring.cue_weight = static_cast<float>(flags.cue_weight);
  options.tracker.face_weight = flags.face_weight;
  if (flags.region_weight > 0) {
    options.tracker.filter.region = true;
    options.tracker.scoring.region_weight = static_cast<float>(flags.region_weight);
  }
  options.tracker.filter.num_threads = flags.threads;
  options.tracker.filter.seed = flags.seed;
  if (flags.particles != 0) options.tracker.filter.num_particles = flags.particles;
  if (flags.layers >= 0) options.tracker.filter.num_layers = flags.layers;
  options.progress = !global.quiet;
  options.Check();
  report::CoachOutputOptions coach;
  coach.athlete_name = flags.athlete_name;
  if (!flags.no_history) coach.history_db = flags.db.empty() ? report::DefaultHistoryPath() : flags.db;
  coach.Check();

  std::error_code error;
  std::filesystem::create_directories(flags.out, error);
  if (error) {
    throw Error(ExitCode::kFailure, "cannot create folder '" + flags.out + "': " + error.message());
  }
  const pipeline::VideoAnalysis result = pipeline::AnalyzeVideo(flags.video, options);
  const std::string path = (std::filesystem::path(flags.out) / "analysis.json").string();
  io::WriteAnalysisFile(path, result.analysis);
  if (!global.quiet) {
    std::fprintf(stderr, "takeoff analyze: %s; wrote %s\n", result.summary.message.c_str(), path.c_str());
  }
  if (flags.no_report) return 0;
  ProgressBar bar("report", result.analysis.video.frames, !global.quiet);
  coach.progress = [&bar](int64_t done, int64_t) { bar.Update(done); };
  const report::CoachOutputSummary summary =
      report::WriteCoachOutputs(result.analysis, flags.video, flags.out, coach);
  bar.Finish();
  if (!global.quiet) std::fprintf(stderr, "takeoff analyze: %s\n", summary.message.c_str());
  return 0;
}

}  // namespace

Subcommand AddAnalyzeCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<AnalyzeFlags>();
  CLI::App* app = parent.add_subcommand(
      "analyze", "Track the athlete in a video and write DIR/analysis.json (3D pose per frame, jumps)");
  app->add_option("video", flags->video, "Video file, image sequence or camera")->required();
  app->add_option("--out", flags->out, "Output folder")->required();
  app->add_option("--camera", flags->camera, "camera.json (intrinsics; pose optional)");
  app->add_option("--background", flags->background, "Image of the empty scene (default: learned)");
  app->add_option("--athlete-height", flags->athlete_height, "Standing height, metres (default: measured)")
      ->check(CLI::Range(0.5, 2.5));
  app->add_option("--athlete-mass", flags->athlete_mass, "Body mass, kg (default: from height and sex)")
      ->check(CLI::Range(10.0, 250.0));
  app->add_option("--sex", flags->sex, "female or male (anthropometric tables; default female)");
  app->add_option("--silhouettes", flags->silhouettes,
                  "Diagnostics: folder of silhouettes NNNN.png to use instead of computed ones "
                  "(e.g. a synthetic clip's masks/, to measure the tracker alone)");
  app->add_option("--keypoints-file", flags->keypoints_file,
                  "Diagnostics: a formats.md file whose 2D keypoints act as the keypoint detector "
                  "(e.g. a synthetic clip's truth.json, to measure a perfect cue)");
  app->add_option("--cue", flags->cue,
                  "Learned keypoint detector inside the tracker: auto (movenet-lightning when installed), "
                  "none, movenet-lightning or movenet-thunder")
      ->check(CLI::IsMember({"auto", "none", "movenet-lightning", "movenet-thunder"}));
  app->add_option("--cue-weight", flags->cue_weight, "Weight of the keypoint-detector term (default 30)")
      ->check(CLI::Range(0.0, 1000.0));
  app->add_option("--region-weight", flags->region_weight,
                  "Weight of the region term against the clone body's learned texture (paper Eq. 3; "
                  "default 0: off, as measured worse on the synthetic clips: docs/tracking.md)")
      ->check(CLI::Range(0.0, 10.0));
  app->add_option("--face-weight", flags->face_weight,
                  "Weight of the detector's face (nose ahead of the ears, the ears' order) in choosing the "
                  "starting heading (default 0: off, as measured no better on the synthetic clips: docs/tracking.md)")
      ->check(CLI::Range(0.0, 100.0));
  app->add_option("--threads", flags->threads, "Worker threads (default: all cores)")
      ->check(CLI::Range(0, 256));
  app->add_option("--particles", flags->particles, "Particles per hypothesis (default 60 with a keypoint cue, 120 without)")
      ->check(CLI::Range(8, 100000));
  app->add_option("--layers", flags->layers, "Annealed refinement layers (default 1)")
      ->check(CLI::Range(0, 10));
  app->add_option("--seed", flags->seed, "Random seed of the particle filter");
  app->add_option("--athlete-name", flags->athlete_name, "The athlete's name (report and history)");
  app->add_option("--db", flags->db,
                  "History database (default $TAKEOFF_HISTORY_DB or ~/.local/share/takeoff/history.db)");
  app->add_flag("--no-history", flags->no_history, "Do not log the analysis to the history");
  app->add_flag("--no-report", flags->no_report,
                "Write analysis.json only (no overlay, report, CSV, exports or history)");
  return {app, [flags, &global] { return RunAnalyze(*flags, global); }};
}

}  // namespace takeoff::app
