#pragma once

// Everything the coach sees, from an analysis and its video, in one call:
// the entry point `takeoff report` and `takeoff analyze` use.
//
// WriteCoachOutputs() writes into `out_dir`, in this order:
//   frames.csv      the motion vector with derivatives (frames_csv.h)
//   keypoints.trc   OpenSim marker trajectories (trc.h)
//   skeleton.bvh    the skeleton motion for Blender (bvh_export.h)
//   overlay.mp4     the overlay video (overlay.h), one pass over the video,
//                   which also grabs the key frames of every jump
//   report.html     the page (html_report.h)
// and then logs the analysis to the history database (history.h) when one
// is given (the database is opened, created or migrated first, so a bad one
// fails before the long work). Every file is written atomically: a failure or a kill never
// leaves a half-written file under its name, and earlier outputs stay as
// they were until their replacement is complete. The history is logged
// last, in one transaction, so a killed run logs nothing rather than an
// analysis whose outputs are missing.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "takeoff/io/analysis_file.h"
#include "takeoff/io/video_sink.h"
#include "takeoff/report/frames_csv.h"
#include "takeoff/report/html_report.h"
#include "takeoff/report/overlay.h"

namespace takeoff::report {

// File names inside the output folder.
inline constexpr const char* kOverlayFile = "overlay.mp4";
inline constexpr const char* kReportFile = "report.html";
inline constexpr const char* kFramesCsvFile = "frames.csv";
inline constexpr const char* kTrcFile = "keypoints.trc";
inline constexpr const char* kBvhFile = "skeleton.bvh";

// Options of WriteCoachOutputs().
struct CoachOutputOptions {
  OverlayOptions overlay;
  io::VideoSinkOptions video;
  FramesCsvOptions csv;
  HtmlReportOptions html;
  std::string athlete_name = "athlete";        // shown in the report and logged
  std::optional<int64_t> session_time_unix_s;  // session date; unset: now
  std::optional<std::string> history_db;       // log the analysis here; unset: no log
  bool write_overlay = true;                   // false: no overlay.mp4, no key frames
  int key_frame_width = 480;                   // width of the embedded key frames, pixels
  // Called after each overlay frame with (frames done, frames expected); may be empty.
  std::function<void(int64_t, int64_t)> progress;
  void Check() const;  // throws InvalidOptions naming the field
};

// What WriteCoachOutputs() did.
struct CoachOutputSummary {
  bool success = false;
  std::string message;                // one line
  std::vector<std::string> files;     // paths written, in order
  int64_t overlay_frames = 0;         // frames of overlay.mp4
  int64_t video_frames_read = 0;      // frames decoded from the video
  std::optional<int64_t> session_id;  // history row, when logged
  double overlay_s = 0.0;             // wall time of the overlay pass
  double elapsed_s = 0.0;             // wall time in all
};

// Writes the coach outputs (see above). Throws InvalidOptions on bad
// options, InputError for an analysis or video that cannot be used (no fps,
// no camera pose, an unreadable video), takeoff::Error on write failures.
CoachOutputSummary WriteCoachOutputs(const io::AnalysisFile& analysis,
                                     const std::string& video_path,
                                     const std::filesystem::path& out_dir,
                                     const CoachOutputOptions& options);

}  // namespace takeoff::report
