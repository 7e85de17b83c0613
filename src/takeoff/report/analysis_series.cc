#include "takeoff/report/analysis_series.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <limits>
#include <numbers>

#include "takeoff/body/joint_angles.h"
#include "takeoff/core/error.h"

namespace takeoff::report {
namespace {

// Frame numbers beyond this are refused (tables hold one entry per frame).
constexpr int64_t kMaxFrames = 10'000'000;

double MeanConfidence(const FrameTable& table, int64_t first, int64_t last) {
  if (last < first) return 0.0;
  double sum = 0.0;
  for (int64_t k = first; k <= last; ++k) {
    const io::FrameRecord* frame = table.at(k);
    if (frame != nullptr && UsablePose(*frame)) sum += std::clamp(frame->confidence, 0.0, 1.0);
  }
  return sum / static_cast<double>(last - first + 1);
}

}  // namespace

bool UsablePose(const io::FrameRecord& frame) {
  return frame.status == io::FrameStatus::kTracked && frame.keypoints_3d.has_value() &&
         frame.com.has_value();
}

FrameTable::FrameTable(const io::AnalysisFile& analysis) {
  int64_t size = std::clamp<int64_t>(analysis.video.frames, 0, kMaxFrames);
  for (const io::FrameRecord& frame : analysis.frames) {
    if (frame.frame < 0 || frame.frame >= kMaxFrames) {
      throw InputError("frame number " + std::to_string(frame.frame) + " is outside [0, " +
                       std::to_string(kMaxFrames) + ")");
    }
    size = std::max(size, frame.frame + 1);
  }
  by_frame_.assign(static_cast<size_t>(size), nullptr);
  for (const io::FrameRecord& frame : analysis.frames) {
    const io::FrameRecord*& slot = by_frame_[static_cast<size_t>(frame.frame)];
    if (slot != nullptr) {
      throw InputError("frame " + std::to_string(frame.frame) + " appears twice in .frames");
    }
    slot = &frame;
  }
  for (const io::FrameRecord* frame : by_frame_) {
    if (frame == nullptr || !UsablePose(*frame)) ++num_lost_;
  }
}

BodySeries BodySeriesOf(const io::AnalysisFile& analysis, const FrameTable& table) {
  const double fps = analysis.video.fps;
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw InputError("the analysis has no frame rate (video.fps = " + std::to_string(fps) + ")");
  }
  BodySeries series;
  series.fps = fps;
  const int64_t n = table.num_frames();
  series.samples.resize(static_cast<size_t>(n));
  series.joint_angles_rad.setConstant(kNumReportedAngles, n,
                                      std::numeric_limits<double>::quiet_NaN());
  for (int64_t k = 0; k < n; ++k) {
    BodySample& sample = series.samples[static_cast<size_t>(k)];
    sample.time_s = static_cast<double>(k) / fps;
    const io::FrameRecord* frame = table.at(k);
    if (frame == nullptr || !UsablePose(*frame)) continue;
    sample.valid = true;
    sample.keypoints_in_world = *frame->keypoints_3d;
    sample.com_in_world = *frame->com;
    if (frame->principal_axis && frame->principal_axis->norm() > 0.0) {
      sample.principal_axis = frame->principal_axis->normalized();
    }
    for (int a = 0; a < kNumReportedAngles; ++a) {
      const auto it = frame->joint_angles_deg.find(std::string(kReportedAngleNames[a]));
      if (it != frame->joint_angles_deg.end()) {
        series.joint_angles_rad(a, k) = it->second * std::numbers::pi / 180.0;
      }
    }
  }
  return series;
}

JumpConfidence ConfidenceOf(const io::JumpRecord& jump, const FrameTable& table) {
  JumpConfidence c;
  c.takeoff = MeanConfidence(table, jump.takeoff_frame - 2, jump.takeoff_frame + 2);
  c.flight = MeanConfidence(table, jump.takeoff_frame, jump.landing_frame);
  c.skill = std::clamp(jump.skill_confidence, 0.0, 1.0);
  for (int64_t k = jump.takeoff_frame; k <= jump.landing_frame; ++k) {
    const io::FrameRecord* frame = table.at(k);
    if (frame == nullptr || !UsablePose(*frame)) ++c.num_lost_flight_frames;
  }
  return c;
}

const io::JumpRecord* JumpAt(const io::AnalysisFile& analysis, int64_t k) {
  for (const io::JumpRecord& jump : analysis.jumps) {
    if (k >= jump.start_frame && k <= jump.end_frame) return &jump;
  }
  return nullptr;
}

std::vector<UnsureStretch> UnsureStretches(const FrameTable& table, double min_confidence) {
  std::vector<UnsureStretch> stretches;
  for (int64_t k = 0; k < table.num_frames(); ++k) {
    const io::FrameRecord* frame = table.at(k);
    const bool lost = frame == nullptr || !UsablePose(*frame);
    const bool unsure = lost || frame->confidence < min_confidence;
    if (!unsure) continue;
    if (!stretches.empty() && stretches.back().last_frame == k - 1 &&
        stretches.back().lost == lost) {
      stretches.back().last_frame = k;
    } else {
      stretches.push_back({k, k, lost});
    }
  }
  return stretches;
}

std::string UtcTimeText(int64_t unix_time_s) {
  const std::time_t t = static_cast<std::time_t>(unix_time_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%d %H:%M UTC", &tm);
  return buffer;
}

}  // namespace takeoff::report
