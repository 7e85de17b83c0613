#pragma once

// report.html: one self-contained page a coach opens offline (no script, no
// external file: styles inline, plots inline SVG, pictures embedded as
// base64 JPEG). It shows the athlete and the session, a summary of the
// tracking, warnings where tracking was unsure, and one card per jump
// (<section class="jump-card">) with every docs/formats.md jump metric and
// its confidence, the key frames (take-off, apex, landing), plots of the
// COM height and velocity, the main joint angles and the what-if curve with
// the optimum marked, and warnings when the jump rests on lost frames.

#include <cstdint>
#include <string>
#include <vector>

#include "takeoff/io/analysis_file.h"
#include "takeoff/motion/savitzky_golay.h"

namespace takeoff::report {

// A picture of one key frame.
struct KeyFrameImage {
  int64_t frame = -1;               // video frame number
  std::vector<unsigned char> jpeg;  // JPEG bytes; empty when the video lacked the frame
};

// The key frames of one jump.
struct JumpKeyFrames {
  KeyFrameImage takeoff, apex, landing;
};

// What the page says about the session besides the analysis.
struct ReportPage {
  std::string athlete_name;               // shown as given
  int64_t analysed_at_unix_s = 0;         // session date
  std::string clip;                       // the video
  std::vector<JumpKeyFrames> key_frames;  // one per jump, or empty: no pictures
};

// Options of ReportHtml().
struct HtmlReportOptions {
  double min_confidence = 0.5;             // tracked frames below this are "unsure"
  SavitzkyGolayFilter::Options smoothing;  // differentiator of the COM velocity plot
  void Check() const;                      // throws InvalidOptions naming the field
};

// Frame of the highest COM in the jump's flight (usable frames only); the
// middle of the flight when none is usable.
int64_t ApexFrame(const io::AnalysisFile& analysis, const io::JumpRecord& jump);

// The page's HTML. Throws InputError when the analysis has no fps.
std::string ReportHtml(const io::AnalysisFile& analysis, const ReportPage& page,
                       const HtmlReportOptions& options = {});

// Base64 (RFC 4648, with padding) of bytes.
std::string Base64(const std::vector<unsigned char>& bytes);

// The page's common <style> (shared with the history page).
const std::string& PageStyle();

}  // namespace takeoff::report
