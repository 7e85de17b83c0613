#include "takeoff/biomech/phases.h"

#include <algorithm>
#include <cmath>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff {

std::string_view PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kStand:
      return "stand";
    case Phase::kApproach:
      return "approach";
    case Phase::kCrouch:
      return "crouch";
    case Phase::kTakeoff:
      return "takeoff";
    case Phase::kFlight:
      return "flight";
    case Phase::kLanding:
      return "landing";
    case Phase::kOther:
      return "other";
  }
  return "other";
}

void PhaseOptions::Check() const {
  CheckOption(approach_speed_mps > 0.0, "approach_speed_mps", approach_speed_mps,
              "approach_speed_mps > 0");
  CheckOption(still_speed_mps > 0.0, "still_speed_mps", still_speed_mps, "still_speed_mps > 0");
  CheckOption(crouch_depth_m > 0.0, "crouch_depth_m", crouch_depth_m, "crouch_depth_m > 0");
  CheckOption(rest_speed_mps > 0.0, "rest_speed_mps", rest_speed_mps, "rest_speed_mps > 0");
  CheckOption(max_crouch_time_s > 0.0, "max_crouch_time_s", max_crouch_time_s,
              "max_crouch_time_s > 0");
  CheckOption(max_landing_time_s > 0.0, "max_landing_time_s", max_landing_time_s,
              "max_landing_time_s > 0");
  smoothing.Check();
}

PhaseLabels LabelPhases(const BodySeries& series, const FootContactSeries& contact,
                        std::vector<JumpMetrics>* jumps, const PhaseOptions& options) {
  options.Check();
  TAKEOFF_CHECK(jumps != nullptr);
  const int num_frames = series.size();
  CheckOption(static_cast<int>(contact.frames.size()) == num_frames, "contact.frames.size()",
              static_cast<double>(contact.frames.size()),
              "contact.frames.size() == number of frames");
  PhaseLabels labels;
  labels.phases.assign(num_frames, Phase::kOther);
  if (num_frames == 0) return labels;

  const std::vector<bool> valid = series.ValidMask();
  Eigen::MatrixXd com(3, num_frames);
  for (int f = 0; f < num_frames; ++f) {
    com.col(f) = valid[f] ? series.samples[f].com_in_world : Eigen::Vector3d::Zero();
  }
  const SignalDerivatives d = SavitzkyGolayFilter(options.smoothing).Apply(com, valid, series.fps);
  auto z = [&](int f) { return d.value(2, f); };
  auto raw_z = [&](int f) { return series.samples[f].com_in_world.z(); };
  auto vz = [&](int f) { return d.first_valid[f] ? d.first(2, f) : 0.0; };
  auto horizontal_speed = [&](int f) {
    return d.first_valid[f] ? d.first.col(f).head<2>().norm() : 0.0;
  };

  // Standing COM height.
  std::vector<double> slow, any_contact;
  for (int f = 0; f < num_frames; ++f) {
    if (!contact.frames[f].valid || !contact.frames[f].any()) continue;
    any_contact.push_back(z(f));
    if (d.first_valid[f] && d.first.col(f).norm() < options.still_speed_mps) slow.push_back(z(f));
  }
  std::vector<double>& heights = slow.size() >= 3 ? slow : any_contact;
  if (!heights.empty()) {
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
    labels.standing_com_height_m = heights[heights.size() / 2];
  }
  const double standing = labels.standing_com_height_m;
  // Frame-to-frame COM speed while standing still is the poses' noise; when
  // it is not well below rest_speed_mps, onsets come from the smoothed COM.
  std::vector<double> still_speeds;
  for (int f = 0; f + 1 < num_frames; ++f) {
    if (!valid[f] || !valid[f + 1] || !contact.frames[f].valid || !contact.frames[f].any()) continue;
    if (!d.first_valid[f] || d.first.col(f).norm() >= options.still_speed_mps) continue;
    still_speeds.push_back(std::abs(raw_z(f + 1) - raw_z(f)) * series.fps);
  }
  double noise_speed = 0.0;
  if (!still_speeds.empty()) {
    std::nth_element(still_speeds.begin(), still_speeds.begin() + still_speeds.size() / 2,
                     still_speeds.end());
    noise_speed = still_speeds[still_speeds.size() / 2] / 0.6745;  // robust std
  }
  const bool noisy = 3.0 * noise_speed > options.rest_speed_mps;

  // Contact frames: stand or approach.
  for (int f = 0; f < num_frames; ++f) {
    if (!contact.frames[f].valid || !contact.frames[f].any()) continue;
    labels.phases[f] =
        horizontal_speed(f) > options.approach_speed_mps ? Phase::kApproach : Phase::kStand;
  }

  const int max_crouch_frames = static_cast<int>(std::ceil(options.max_crouch_time_s * series.fps));
  const int max_landing_frames =
      static_cast<int>(std::ceil(options.max_landing_time_s * series.fps));
  // Start frames first (each limited by the previous landing), then landings
  // (each limited by the next start).
  int previous_landing = -1;
  for (JumpMetrics& jump : *jumps) {
    const int earliest =
        std::max({previous_landing + 1, jump.takeoff_frame - max_crouch_frames, 0});
    int lowest = jump.takeoff_frame;
    for (int f = jump.takeoff_frame; f >= earliest; --f) {
      if (valid[f] && (!valid[lowest] || z(f) < z(lowest))) lowest = f;
    }
    int start = std::min(lowest + 1, jump.takeoff_frame);
    const bool low = valid[lowest] && z(lowest) < standing - options.crouch_depth_m;
    if (low) {
      // The countermovement starts where the COM starts descending: walk
      // back from the lowest point while the raw COM still descends faster
      // than rest_speed_mps towards the next frame.
      start = lowest;
      while (start - 1 >= earliest && valid[start - 1] &&
             (noisy ? z(start - 1) < standing - options.crouch_depth_m ||
                          vz(start - 1) < -options.still_speed_mps
                    : (raw_z(start - 1) - raw_z(start)) * series.fps > options.rest_speed_mps)) {
        --start;
      }
    }
    jump.start_frame = start;
    for (int f = start; f <= jump.takeoff_frame; ++f) {
      if (!valid[f]) continue;
      labels.phases[f] = (low && f <= lowest) ? Phase::kCrouch : Phase::kTakeoff;
    }
    for (int f = jump.takeoff_frame + 1; f < jump.landing_frame; ++f) {
      labels.phases[f] = valid[f] ? Phase::kFlight : Phase::kOther;
      for (const HandSupport& support : jump.hand_supports) {
        const double t = series.samples[f].time_s;
        if (t >= support.down_time_s && t < support.up_time_s) labels.phases[f] = Phase::kOther;
      }
    }
    previous_landing = jump.landing_frame;
  }
  for (size_t j = 0; j < jumps->size(); ++j) {
    JumpMetrics& jump = (*jumps)[j];
    const int limit =
        std::min({j + 1 < jumps->size() ? (*jumps)[j + 1].start_frame - 1 : num_frames - 1,
                  jump.landing_frame + max_landing_frames, num_frames - 1});
    // The landing ends when the COM, past its lowest point, has come to
    // rest: the first frame from which the raw COM moves slower than
    // rest_speed_mps vertically is standing again.
    int end = jump.landing_frame;
    bool passed_lowest = false;
    for (int f = jump.landing_frame; f <= limit; ++f) {
      if (!valid[f]) {
        end = f;
        continue;
      }
      const bool next_valid = f + 1 < num_frames && valid[f + 1];
      const double rise_mps = next_valid ? (raw_z(f + 1) - raw_z(f)) * series.fps : 0.0;
      const bool at_rest = noisy ? std::abs(vz(f)) < options.still_speed_mps
                                 : next_valid && std::abs(rise_mps) < options.rest_speed_mps;
      if (passed_lowest && f > jump.landing_frame && at_rest &&
          z(f) >= standing - options.crouch_depth_m) {
        break;  // at rest: this frame is standing again
      }
      end = f;
      if (!passed_lowest) passed_lowest = noisy ? vz(f) >= 0.0 : next_valid && rise_mps > 0.0;
    }
    jump.end_frame = end;
    for (int f = jump.landing_frame; f <= end; ++f) {
      if (valid[f]) labels.phases[f] = Phase::kLanding;
    }
  }
  return labels;
}

}  // namespace takeoff
