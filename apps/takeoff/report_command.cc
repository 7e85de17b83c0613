// `takeoff report`: the coach outputs of an existing analysis (overlay.mp4,
// report.html, frames.csv, keypoints.trc, skeleton.bvh) written into --out,
// and the analysis logged to the history database. `takeoff analyze` calls
// the same library function (report/coach_outputs.h) at its end.

#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/core/progress.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/camera_file.h"
#include "takeoff/report/coach_outputs.h"
#include "takeoff/report/history.h"

namespace takeoff::app {
namespace {

struct ReportFlags {
  std::string analysis;
  std::string video;
  std::string out;
  std::string camera;  // replaces the analysis' camera when given
  std::string db;      // "" : report::DefaultHistoryPath()
  bool no_history = false;
  bool no_overlay = false;
  std::string athlete_name = "athlete";
  std::string date;  // "" : now
};

int RunReport(const ReportFlags& flags, const GlobalFlags& global) {
  report::CoachOutputOptions options;
  options.athlete_name = flags.athlete_name;
  options.write_overlay = !flags.no_overlay;
  if (!flags.date.empty()) {
    const std::optional<int64_t> date = report::ParseIsoUtc(flags.date);
    if (!date) {
      throw UsageError("--date: '" + flags.date + "' is not YYYY-MM-DD[THH:MM[:SS]] (UTC)");
    }
    options.session_time_unix_s = *date;
  }
  if (!flags.no_history)
    options.history_db = flags.db.empty() ? report::DefaultHistoryPath() : flags.db;
  options.Check();

  io::AnalysisFile analysis = io::ReadAnalysisFile(flags.analysis);
  if (!flags.camera.empty()) analysis.camera = io::ReadCameraFile(flags.camera);

  ProgressBar bar("report", analysis.video.frames, !global.quiet);
  options.progress = [&bar](int64_t done, int64_t) { bar.Update(done); };
  const report::CoachOutputSummary summary =
      report::WriteCoachOutputs(analysis, flags.video, flags.out, options);
  bar.Finish();
  if (!global.quiet) std::fprintf(stderr, "takeoff report: %s\n", summary.message.c_str());
  return 0;
}

}  // namespace

Subcommand AddReportCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<ReportFlags>();
  CLI::App* app = parent.add_subcommand("report",
                                        "Coach outputs of an analysis: overlay.mp4, report.html, "
                                        "frames.csv, .trc, .bvh; logs history");
  app->add_option("--analysis", flags->analysis, "analysis.json (or truth.json) to report")
      ->required();
  app->add_option("--video", flags->video, "The analysed video")->required();
  app->add_option("--out", flags->out, "Folder for the outputs (created when missing)")->required();
  app->add_option("--camera", flags->camera, "camera.json replacing the analysis' camera");
  app->add_option(
      "--db", flags->db,
      "History database (default $TAKEOFF_HISTORY_DB or ~/.local/share/takeoff/history.db)");
  app->add_flag("--no-history", flags->no_history, "Do not log the analysis to the history");
  app->add_flag("--no-overlay", flags->no_overlay, "Skip overlay.mp4 (and the key-frame pictures)");
  app->add_option("--athlete-name", flags->athlete_name, "The athlete's name (report and history)");
  app->add_option("--date", flags->date, "Session date, YYYY-MM-DD[THH:MM[:SS]] UTC (default now)");
  return Subcommand{app, [flags, &global] { return RunReport(*flags, global); }};
}

}  // namespace takeoff::app
