#include "takeoff/report/frames_csv.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string_view>
#include <vector>

#include "takeoff/body/joint_angles.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/motion/motion_vector.h"
#include "takeoff/report/analysis_series.h"
#include "takeoff/report/streamed_text.h"

namespace takeoff::report {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// One channel of the motion vector as it appears in the file.
struct Channel {
  std::string name;  // column stem
  std::string unit;  // "deg" or "m"
  double scale = 1;  // file units per code unit
};

std::vector<Channel> Channels() {
  std::vector<Channel> channels;
  for (const std::string_view name : kReportedAngleNames) {
    channels.push_back({std::string(name), "deg", kDegPerRad});
  }
  for (const char* axis : {"x", "y", "z"})
    channels.push_back({std::string("root_") + axis, "m", 1});
  for (const char* axis : {"x", "y", "z"}) {
    channels.push_back({std::string("root_rotation_") + axis, "deg", kDegPerRad});
  }
  for (const char* axis : {"x", "y", "z"}) channels.push_back({std::string("com_") + axis, "m", 1});
  channels.push_back({"axis_alpha", "deg", kDegPerRad});
  channels.push_back({"axis_beta", "deg", kDegPerRad});
  return channels;
}

void AppendNumber(double value, std::string* line) {
  line->push_back(',');
  if (!std::isfinite(value)) return;
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", value);
  line->append(buffer);
}

}  // namespace

std::vector<std::string> FramesCsvColumns() {
  std::vector<std::string> columns = {"frame", "time_s", "status", "confidence", "phase"};
  for (const Channel& c : Channels()) {
    columns.push_back(c.name + "_" + c.unit);
    columns.push_back(c.name + "_vel_" + c.unit + "ps");
    columns.push_back(c.name + "_acc_" + c.unit + "ps2");
  }
  return columns;
}

namespace {

// Emits the CSV to `out(std::string_view)` one line at a time.
template <typename Out>
void EmitFramesCsv(const io::AnalysisFile& analysis, const FramesCsvOptions& options, Out& out) {
  options.Check();
  const FrameTable table(analysis);
  const BodySeries series = BodySeriesOf(analysis, table);
  const MotionSeries motion = ComputeMotionSeries(series, options.smoothing);
  const SignalDerivatives& d = motion.derivatives;
  const std::vector<Channel> channels = Channels();

  std::string line;
  const std::vector<std::string> columns = FramesCsvColumns();
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i > 0) line.push_back(',');
    line += columns[i];
  }
  line.push_back('\n');
  out(line);

  for (int64_t k = 0; k < table.num_frames(); ++k) {
    const io::FrameRecord* frame = table.at(k);
    line = std::to_string(k);
    AppendNumber(static_cast<double>(k) / analysis.video.fps, &line);
    line.push_back(',');
    line += frame ? io::FrameStatusName(frame->status) : "lost";
    AppendNumber(frame ? frame->confidence : 0.0, &line);
    line.push_back(',');
    line += frame ? io::PhaseName(frame->phase) : "other";
    const auto col = static_cast<Eigen::Index>(k);
    for (size_t c = 0; c < channels.size(); ++c) {
      const auto row = static_cast<Eigen::Index>(c);
      const double nan = std::nan("");
      const double scale = channels[c].scale;
      AppendNumber(d.valid[k] ? d.value(row, col) * scale : nan, &line);
      AppendNumber(d.first_valid[k] ? d.first(row, col) * scale : nan, &line);
      AppendNumber(d.second_valid[k] ? d.second(row, col) * scale : nan, &line);
    }
    line.push_back('\n');
    out(line);
  }
}

}  // namespace

std::string FramesCsvText(const io::AnalysisFile& analysis, const FramesCsvOptions& options) {
  std::string text;
  auto append = [&text](std::string_view piece) { text += piece; };
  EmitFramesCsv(analysis, options, append);
  return text;
}

void WriteFramesCsv(const std::string& path, const io::AnalysisFile& analysis,
                    const FramesCsvOptions& options) {
  internal::StreamedText file(path);
  EmitFramesCsv(analysis, options, file);
  file.Commit();
}

}  // namespace takeoff::report
