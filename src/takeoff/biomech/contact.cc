#include "takeoff/biomech/contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

// Whether the wrist `k` of frame f is low and still (contact.h).
bool HandDown(const BodySeries& series, int f, Keypoint k, const FootContactOptions& options) {
  const BodySample& s = series.samples[f];
  if (s.at(k).z() >= options.hand_max_height_m) return false;
  double slowest = std::numeric_limits<double>::infinity();
  for (const int g : {f - 1, f + 1}) {
    if (g < 0 || g >= series.size() || !series.samples[g].valid) continue;
    const double dt = std::abs(series.samples[g].time_s - s.time_s);
    if (dt <= 0.0) continue;
    slowest = std::min(slowest, (series.samples[g].at(k) - s.at(k)).norm() / dt);
  }
  return slowest < options.hand_max_speed_mps;
}

}  // namespace

void FootContactOptions::Check() const {
  CheckOption(clearance_threshold_m > 0.0, "clearance_threshold_m", clearance_threshold_m,
              "clearance_threshold_m > 0");
  CheckOption(max_vertical_speed_mps > 0.0, "max_vertical_speed_mps", max_vertical_speed_mps,
              "max_vertical_speed_mps > 0");
  CheckOption(reference_quantile >= 0.0 && reference_quantile <= 1.0, "reference_quantile",
              reference_quantile, "0 <= reference_quantile <= 1");
  smoothing.Check();
  CheckOption(hand_max_height_m > 0.0, "hand_max_height_m", hand_max_height_m,
              "hand_max_height_m > 0");
  CheckOption(hand_max_speed_mps > 0.0, "hand_max_speed_mps", hand_max_speed_mps,
              "hand_max_speed_mps > 0");
}

FootContactSeries DetectFootContact(const BodySeries& series, const FootContactOptions& options) {
  options.Check();
  CheckOption(series.fps > 0.0, "fps", series.fps, "fps > 0");
  const int num_frames = series.size();
  const std::vector<bool> valid = series.ValidMask();
  FootContactSeries result;
  result.frames.assign(num_frames, FootContact{});
  result.clearance_threshold_m = options.clearance_threshold_m;

  Eigen::MatrixXd heights = Eigen::MatrixXd::Zero(4, num_frames);
  for (int k = 0; k < 4; ++k) {
    std::vector<double> values;
    for (int f = 0; f < num_frames; ++f) {
      if (!valid[f]) continue;
      heights(k, f) = series.samples[f].at(kFootKeypoints[k]).z();
      values.push_back(heights(k, f));
    }
    if (values.empty()) continue;
    const size_t rank = static_cast<size_t>(
        std::floor(options.reference_quantile * static_cast<double>(values.size() - 1)));
    std::nth_element(values.begin(), values.begin() + rank, values.end());
    result.reference_height_m[k] = values[rank];
  }
  const SignalDerivatives smooth =
      SavitzkyGolayFilter(options.smoothing).Apply(heights, valid, series.fps);

  for (int f = 0; f < num_frames; ++f) {
    if (!valid[f]) continue;
    FootContact& c = result.frames[f];
    c.valid = true;
    c.raw_clearance_m = std::numeric_limits<double>::infinity();
    bool down[4];
    double clearance[4];
    for (int k = 0; k < 4; ++k) {
      clearance[k] = smooth.value(k, f) - result.reference_height_m[k];
      const double speed = smooth.first_valid[f] ? std::abs(smooth.first(k, f)) : 0.0;
      down[k] =
          clearance[k] < options.clearance_threshold_m && speed < options.max_vertical_speed_mps;
      c.raw_clearance_m = std::min(c.raw_clearance_m, heights(k, f) - result.reference_height_m[k]);
    }
    c.left = down[0] || down[1];
    c.right = down[2] || down[3];
    c.left_clearance_m = std::min(clearance[0], clearance[1]);
    c.right_clearance_m = std::min(clearance[2], clearance[3]);
    c.left_hand = HandDown(series, f, Keypoint::kLeftWrist, options);
    c.right_hand = HandDown(series, f, Keypoint::kRightWrist, options);
  }
  return result;
}

}  // namespace takeoff
