#include "takeoff/report/trc.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string_view>

#include "takeoff/core/error.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/report/analysis_series.h"
#include "takeoff/report/streamed_text.h"

namespace takeoff::report {
namespace {

std::string Number(double value, const char* format = "%.6f") {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// Splits a line at tabs, keeping empty cells; strips a trailing '\r'.
std::vector<std::string> Cells(std::string line) {
  if (!line.empty() && line.back() == '\r') line.pop_back();
  std::vector<std::string> cells;
  size_t start = 0;
  while (true) {
    const size_t tab = line.find('\t', start);
    cells.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) break;
    start = tab + 1;
  }
  return cells;
}

[[noreturn]] void Fail(const std::string& label, int line, const std::string& what) {
  throw InputError(label + ":" + std::to_string(line) + ": " + what);
}

double ParseDouble(const std::string& cell, const std::string& label, int line,
                   const std::string& field) {
  try {
    size_t used = 0;
    const double value = std::stod(cell, &used);
    if (used == cell.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  Fail(label, line, field + " must be a number, got '" + cell + "'");
}

int ParseInt(const std::string& cell, const std::string& label, int line,
             const std::string& field) {
  const double value = ParseDouble(cell, label, line, field);
  if (value != std::floor(value)) Fail(label, line, field + " must be an integer, got " + cell);
  return static_cast<int>(value);
}

}  // namespace

Eigen::Vector3d OpenSimFromWorld(const Eigen::Vector3d& p) { return {p.x(), p.z(), -p.y()}; }
Eigen::Vector3d WorldFromOpenSim(const Eigen::Vector3d& p) { return {p.x(), -p.z(), p.y()}; }

namespace {

// Emits the file to `out(std::string_view)`: the header, then one line per frame.
template <typename Out>
void EmitTrc(const io::AnalysisFile& analysis, const std::string& file_name, Out& out) {
  const double fps = analysis.video.fps;
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw InputError("the analysis has no frame rate (video.fps = " + std::to_string(fps) + ")");
  }
  const FrameTable table(analysis);
  const std::string rate = Number(fps, "%.4f");
  const std::string frames = std::to_string(table.num_frames());
  std::string text = "PathFileType\t4\t(X/Y/Z)\t" + file_name + "\n";
  text +=
      "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame"
      "\tOrigNumFrames\n";
  text += rate + "\t" + rate + "\t" + frames + "\t" + std::to_string(kNumKeypoints) + "\tm\t" +
          rate + "\t1\t" + frames + "\n";
  std::string names = "Frame#\tTime";
  std::string axes = "\t";
  for (int m = 0; m < kNumKeypoints; ++m) {
    // Appended piecewise: `"\t" + std::string` trips GCC 12's false -Wrestrict (bug 105329).
    names += '\t';
    names += io::kKeypointNames[m];
    names += "\t\t";
    const std::string i = std::to_string(m + 1);
    for (const char axis : {'X', 'Y', 'Z'}) {
      axes += '\t';
      axes += axis;
      axes += i;
    }
  }
  text += names + "\n" + axes + "\n\n";
  out(text);
  for (int64_t k = 0; k < table.num_frames(); ++k) {
    text = std::to_string(k + 1) + "\t" + Number(static_cast<double>(k) / fps);
    const io::FrameRecord* frame = table.at(k);
    const bool usable = frame != nullptr && UsablePose(*frame);
    for (int m = 0; m < kNumKeypoints; ++m) {
      if (!usable) {
        text += "\t\t\t";
        continue;
      }
      const Eigen::Vector3d p = OpenSimFromWorld((*frame->keypoints_3d)[m]);
      for (const double v : {p.x(), p.y(), p.z()}) {
        text += '\t';
        text += Number(v);
      }
    }
    text += "\n";
    out(text);
  }
}

}  // namespace

std::string TrcText(const io::AnalysisFile& analysis, const std::string& file_name) {
  std::string text;
  auto append = [&text](std::string_view piece) { text += piece; };
  EmitTrc(analysis, file_name, append);
  return text;
}

void WriteTrc(const std::string& path, const io::AnalysisFile& analysis) {
  internal::StreamedText file(path);
  EmitTrc(analysis, std::filesystem::path(path).filename().string(), file);
  file.Commit();
}

TrcFile ParseTrc(const std::string& text, const std::string& label) {
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (lines.size() < 5) Fail(label, static_cast<int>(lines.size()), "too short for a TRC header");

  TrcFile trc;
  const std::vector<std::string> first = Cells(lines[0]);
  if (first.size() < 4 || first[0] != "PathFileType" || first[1] != "4" || first[2] != "(X/Y/Z)") {
    Fail(label, 1, "expected 'PathFileType<TAB>4<TAB>(X/Y/Z)<TAB>name'");
  }
  trc.file_name = first[3];
  const std::vector<std::string> keys = Cells(lines[1]);
  const std::vector<std::string> values = Cells(lines[2]);
  const std::vector<std::string> expected = {"DataRate",           "CameraRate",   "NumFrames",
                                             "NumMarkers",         "Units",        "OrigDataRate",
                                             "OrigDataStartFrame", "OrigNumFrames"};
  if (keys.size() < expected.size() || values.size() < expected.size()) {
    Fail(label, 2, "expected the 8 header fields DataRate .. OrigNumFrames");
  }
  for (size_t i = 0; i < expected.size(); ++i) {
    if (keys[i] != expected[i]) Fail(label, 2, "header field " + expected[i] + " missing");
  }
  trc.data_rate = ParseDouble(values[0], label, 3, "DataRate");
  trc.camera_rate = ParseDouble(values[1], label, 3, "CameraRate");
  trc.num_frames = ParseInt(values[2], label, 3, "NumFrames");
  trc.num_markers = ParseInt(values[3], label, 3, "NumMarkers");
  trc.units = values[4];
  trc.orig_data_rate = ParseDouble(values[5], label, 3, "OrigDataRate");
  trc.orig_data_start_frame = ParseInt(values[6], label, 3, "OrigDataStartFrame");
  trc.orig_num_frames = ParseInt(values[7], label, 3, "OrigNumFrames");

  const std::vector<std::string> names = Cells(lines[3]);
  if (names.size() < 2 || names[0] != "Frame#" || names[1] != "Time") {
    Fail(label, 4, "expected 'Frame#<TAB>Time' and the marker names");
  }
  for (size_t i = 2; i < names.size(); i += 3) {
    if (!names[i].empty()) trc.markers.push_back(names[i]);
  }
  if (static_cast<int>(trc.markers.size()) != trc.num_markers) {
    Fail(label, 4,
         "NumMarkers is " + std::to_string(trc.num_markers) + " but " +
             std::to_string(trc.markers.size()) + " names follow");
  }
  const std::vector<std::string> axes = Cells(lines[4]);
  for (int m = 0; m < trc.num_markers; ++m) {
    const std::string i = std::to_string(m + 1);
    const size_t at = 2 + 3 * static_cast<size_t>(m);
    if (axes.size() < at + 3 || axes[at] != "X" + i || axes[at + 1] != "Y" + i ||
        axes[at + 2] != "Z" + i) {
      Fail(label, 5, "expected coordinate labels X" + i + " Y" + i + " Z" + i);
    }
  }

  for (size_t l = 5; l < lines.size(); ++l) {
    const int line_number = static_cast<int>(l) + 1;
    const std::vector<std::string> cells = Cells(lines[l]);
    if (cells.size() == 1 && cells[0].empty()) continue;  // blank line
    if (cells.size() < 2 + 3 * static_cast<size_t>(trc.num_markers)) {
      Fail(label, line_number,
           "row has " + std::to_string(cells.size()) + " cells, expected " +
               std::to_string(2 + 3 * trc.num_markers));
    }
    trc.frame_numbers.push_back(ParseInt(cells[0], label, line_number, "Frame#"));
    trc.times_s.push_back(ParseDouble(cells[1], label, line_number, "Time"));
    std::vector<std::optional<Eigen::Vector3d>>& row = trc.positions.emplace_back();
    for (int m = 0; m < trc.num_markers; ++m) {
      const size_t at = 2 + 3 * static_cast<size_t>(m);
      if (cells[at].empty() && cells[at + 1].empty() && cells[at + 2].empty()) {
        row.emplace_back();
        continue;
      }
      row.emplace_back(Eigen::Vector3d(ParseDouble(cells[at], label, line_number, "X"),
                                       ParseDouble(cells[at + 1], label, line_number, "Y"),
                                       ParseDouble(cells[at + 2], label, line_number, "Z")));
    }
  }
  if (static_cast<int>(trc.positions.size()) != trc.num_frames) {
    Fail(label, static_cast<int>(lines.size()),
         "NumFrames is " + std::to_string(trc.num_frames) + " but " +
             std::to_string(trc.positions.size()) + " rows follow");
  }
  return trc;
}

}  // namespace takeoff::report
