#include "takeoff/report/coach_outputs.h"

#include <chrono>
#include <ctime>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "takeoff/core/error.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/io/video_source.h"
#include "takeoff/report/analysis_series.h"
#include "takeoff/report/bvh_export.h"
#include "takeoff/report/history.h"
#include "takeoff/report/trc.h"

namespace takeoff::report {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

std::vector<unsigned char> Jpeg(const cv::Mat& image, int width) {
  cv::Mat small;
  const double scale = std::min(1.0, static_cast<double>(width) / image.cols);
  cv::resize(image, small, cv::Size(), scale, scale, cv::INTER_AREA);
  std::vector<unsigned char> bytes;
  cv::imencode(".jpg", small, bytes, {cv::IMWRITE_JPEG_QUALITY, 85});
  return bytes;
}

// Draws the overlay of every video frame into overlay.mp4 and grabs the key
// frames (the drawn picture without the panel).
void WriteOverlay(const io::AnalysisFile& analysis, const FrameTable& table,
                  const std::string& video_path, const std::string& path,
                  const CoachOutputOptions& options, std::vector<JumpKeyFrames>* key_frames,
                  CoachOutputSummary* summary) {
  std::unique_ptr<io::VideoSource> video = io::OpenVideo(video_path);
  const io::VideoProperties& props = video->properties();
  const double fps = analysis.video.fps;
  OverlayRenderer renderer(CameraOf(analysis.camera), props.width, props.height, fps,
                           options.overlay);
  io::VideoSink sink(path, renderer.output_width(), renderer.output_height(), fps, options.video);

  key_frames->assign(analysis.jumps.size(), {});
  for (size_t i = 0; i < analysis.jumps.size(); ++i) {
    (*key_frames)[i].takeoff.frame = analysis.jumps[i].takeoff_frame;
    (*key_frames)[i].apex.frame = ApexFrame(analysis, analysis.jumps[i]);
    (*key_frames)[i].landing.frame = analysis.jumps[i].landing_frame;
  }
  const int64_t expected = std::max<int64_t>(table.num_frames(), props.frame_count);
  cv::Mat image, drawn;
  io::FrameStamp stamp;
  int last_jump = 0;
  while (video->Read(&image, &stamp)) {
    const int64_t k = stamp.index;
    const io::JumpRecord* jump = JumpAt(analysis, k);
    if (jump != nullptr) last_jump = static_cast<int>(jump - analysis.jumps.data()) + 1;
    renderer.Draw(k, image, table.at(k), jump, last_jump, &drawn);
    sink.Write(drawn);
    const cv::Mat view = drawn(cv::Rect(0, 0, renderer.view_width(), drawn.rows));
    for (JumpKeyFrames& keys : *key_frames) {
      for (KeyFrameImage* key : {&keys.takeoff, &keys.apex, &keys.landing}) {
        if (key->frame == k) key->jpeg = Jpeg(view, options.key_frame_width);
      }
    }
    ++summary->video_frames_read;
    if (options.progress) options.progress(summary->video_frames_read, expected);
  }
  if (video->status() == io::StreamStatus::kFailed) {
    throw InputError("video '" + video_path + "': " + video->StatusMessage());
  }
  sink.Close();
  summary->overlay_frames = sink.frames_written();
}

}  // namespace

void CoachOutputOptions::Check() const {
  overlay.Check();
  video.Check();
  csv.Check();
  html.Check();
  CheckOption(!athlete_name.empty(), "athlete_name.size()", 0, "a non-empty athlete name");
  CheckOption(key_frame_width >= 16 && key_frame_width <= 4096, "key_frame_width", key_frame_width,
              "16 <= key_frame_width <= 4096");
  if (history_db) {
    CheckOption(!history_db->empty(), "history_db.size()", 0, "a non-empty database path");
  }
}

CoachOutputSummary WriteCoachOutputs(const io::AnalysisFile& analysis,
                                     const std::string& video_path,
                                     const std::filesystem::path& out_dir,
                                     const CoachOutputOptions& options) {
  const auto start = Clock::now();
  options.Check();
  const FrameTable table(analysis);
  if (!(analysis.video.fps > 0.0)) {
    throw InputError(
        "the analysis has no frame rate (video.fps = " + std::to_string(analysis.video.fps) + ")");
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (!std::filesystem::is_directory(out_dir)) {
    throw Error(ExitCode::kFailure,
                "cannot create the output folder '" + out_dir.string() + "': " + ec.message());
  }
  // Opened first so a bad database fails before the long work; written last.
  std::unique_ptr<HistoryDb> db;
  if (options.history_db) db = std::make_unique<HistoryDb>(*options.history_db);
  CoachOutputSummary summary;
  const auto file = [&](const char* name) { return (out_dir / name).string(); };

  WriteFramesCsv(file(kFramesCsvFile), analysis, options.csv);
  summary.files.push_back(file(kFramesCsvFile));
  WriteTrc(file(kTrcFile), analysis);
  summary.files.push_back(file(kTrcFile));
  WriteBvh(file(kBvhFile), analysis);
  summary.files.push_back(file(kBvhFile));

  ReportPage page;
  page.athlete_name = options.athlete_name;
  page.analysed_at_unix_s =
      options.session_time_unix_s.value_or(static_cast<int64_t>(std::time(nullptr)));
  page.clip = video_path;
  if (options.write_overlay) {
    const auto overlay_start = Clock::now();
    WriteOverlay(analysis, table, video_path, file(kOverlayFile), options, &page.key_frames,
                 &summary);
    summary.overlay_s = Seconds(overlay_start);
    summary.files.push_back(file(kOverlayFile));
  }
  io::WriteFileAtomically(file(kReportFile), ReportHtml(analysis, page, options.html));
  summary.files.push_back(file(kReportFile));

  if (db) {
    SessionInfo session;
    session.athlete = options.athlete_name;
    session.analysed_at_unix_s = page.analysed_at_unix_s;
    session.clip = video_path;
    session.outputs_dir = out_dir.string();
    summary.session_id = db->LogAnalysis(session, analysis);
  }
  summary.success = true;
  summary.elapsed_s = Seconds(start);
  summary.message = "wrote " + std::to_string(summary.files.size()) + " files to " +
                    out_dir.string() + " (" + std::to_string(analysis.jumps.size()) + " jumps, " +
                    std::to_string(summary.overlay_frames) + " overlay frames)" +
                    (summary.session_id ? "; logged to " + *options.history_db : "");
  return summary;
}

}  // namespace takeoff::report
