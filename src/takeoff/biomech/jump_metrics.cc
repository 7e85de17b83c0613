#include "takeoff/biomech/jump_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "takeoff/biomech/rotation.h"
#include "takeoff/core/error.h"

namespace takeoff {
namespace {

// Frame classes for the flight search.
enum class FrameState { kContact, kAir, kLost };

double Median(std::vector<double> values) {
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  double median = values[mid];
  if (values.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + mid));
  }
  return median;
}

// Sub-frame instant of leaving (`rising`) or reaching the floor from frames
// [begin, end] of the series; see jump_metrics.h.
std::optional<double> ParabolaInstant(const BodySeries& series, const FootContactSeries& contact,
                                      const BallisticFit& fit, int begin, int end, bool rising,
                                      const JumpMetricsOptions& options) {
  const double apex_time = fit.ApexTime();
  std::vector<double> instants;
  std::optional<double> lowest_instant;  // from the lowest frame above the range, if none in it
  double lowest_clearance = std::numeric_limits<double>::infinity();
  for (int f = std::max(begin, 0); f <= std::min(end, series.size() - 1); ++f) {
    const FootContact& c = contact.frames[f];
    if (!c.valid) continue;
    const double t = series.samples[f].time_s;
    if (rising ? t >= apex_time : t <= apex_time) continue;
    const double clearance = c.raw_clearance_m;
    if (clearance < options.liftoff_min_clearance_m) continue;
    const std::optional<double> instant =
        fit.TimeAtHeight(fit.PositionAt(t).z() - clearance, rising);
    if (!instant) continue;
    if (clearance <= options.liftoff_max_clearance_m) {
      instants.push_back(*instant);
    } else if (clearance < lowest_clearance) {
      lowest_clearance = clearance;
      lowest_instant = instant;
    }
  }
  if (instants.empty()) return lowest_instant;
  return Median(instants);
}

// Sub-frame instant from each foot keypoint's own trajectory: its height
// relative to the fitted COM, r(t) = z_k(t) − z_fit(t), is extrapolated from
// the first (`rising`) or last airborne frames where that keypoint is proved
// off the floor, by a polynomial of degree `order` through order + 1 frames,
// and the instant solves z_fit(t) + r(t) = reference height of k. Rising:
// the latest keypoint instant (the last foot point to leave); falling: the
// earliest (the first to touch). `edge` is the last contact frame (rising)
// or the first contact frame (falling); the root is searched between the
// sample `search` frames beyond it and the nearest proving frame.
std::optional<double> ExtrapolatedInstant(const BodySeries& series,
                                          const FootContactSeries& contact,
                                          const BallisticFit& fit, int edge, int first_air,
                                          int last_air, bool rising,
                                          const JumpMetricsOptions& options) {
  const int order = options.instant_extrapolation_order;
  const int n = series.size();
  std::optional<double> result;
  for (int k = 0; k < 4; ++k) {
    std::vector<double> ts, rs;
    const int step = rising ? 1 : -1;
    for (int f = rising ? first_air : last_air;
         f >= first_air && f <= last_air && static_cast<int>(ts.size()) <= order; f += step) {
      const BodySample& s = series.samples[f];
      if (!s.valid) break;
      const double clearance = contact.Clearance(s, k);
      if (clearance < options.liftoff_min_clearance_m) {
        if (ts.empty()) continue;
        break;
      }
      ts.push_back(s.time_s);
      rs.push_back(s.at(kFootKeypoints[k]).z() - fit.PositionAt(s.time_s).z());
    }
    if (static_cast<int>(ts.size()) <= order) continue;
    // Lagrange polynomial through (ts, rs).
    auto r = [&](double t) {
      double sum = 0.0;
      for (size_t i = 0; i < ts.size(); ++i) {
        double term = rs[i];
        for (size_t j = 0; j < ts.size(); ++j) {
          if (j != i) term *= (t - ts[j]) / (ts[i] - ts[j]);
        }
        sum += term;
      }
      return sum;
    };
    auto clearance_at = [&](double t) {
      return fit.PositionAt(t).z() + r(t) - contact.reference_height_m[k];
    };
    const int far_frame =
        std::clamp(edge - step * (options.instant_search_frames - 1), 0, n - 1);
    double near_t = ts.front();
    double far_t = series.samples[far_frame].time_s;
    if (clearance_at(near_t) <= 0.0) continue;
    if (clearance_at(far_t) > 0.0) continue;  // no crossing in reach
    for (int i = 0; i < 60; ++i) {  // bisection: far side below the floor, near side above
      const double mid = 0.5 * (near_t + far_t);
      (clearance_at(mid) > 0.0 ? near_t : far_t) = mid;
    }
    const double instant = 0.5 * (near_t + far_t);
    if (!result || (rising ? instant > *result : instant < *result)) result = instant;
  }
  return result;
}

// Interpolated instant where the raw clearance crosses the lift-off
// clearance between the last frame below it and the first frame above it
// (`rising`), or the reverse, searching frames [begin, end].
double ThresholdInstant(const BodySeries& series, const FootContactSeries& contact, int begin,
                        int end, bool rising, const JumpMetricsOptions& options) {
  const double level = options.liftoff_min_clearance_m;
  int below = -1, above = -1;
  for (int f = std::max(begin, 0); f + 1 <= std::min(end, series.size() - 1); ++f) {
    const FootContact& c0 = contact.frames[f];
    const FootContact& c1 = contact.frames[f + 1];
    if (!c0.valid || !c1.valid) continue;
    const bool crosses = rising ? (c0.raw_clearance_m < level && c1.raw_clearance_m >= level)
                                : (c0.raw_clearance_m >= level && c1.raw_clearance_m < level);
    if (crosses) {
      below = f;
      above = f + 1;
      if (!rising) break;  // the first crossing down; for rising keep the last one up
    }
  }
  if (below < 0) {
    return 0.5 * (series.samples[std::max(begin, 0)].time_s +
                  series.samples[std::min(end, series.size() - 1)].time_s);
  }
  const double c0 = contact.frames[below].raw_clearance_m;
  const double c1 = contact.frames[above].raw_clearance_m;
  const double fraction = std::clamp((level - c0) / (c1 - c0), 0.0, 1.0);
  const double t0 = series.samples[below].time_s;
  return t0 + fraction * (series.samples[above].time_s - t0);
}

// Largest horizontal distance between the foot keypoints on the floor.
double BaseOfSupport(const BodySample& sample, const FootContactSeries& contact) {
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < 4; ++k) {
    if (contact.Clearance(sample, k) < contact.clearance_threshold_m) {
      points.push_back(sample.at(kFootKeypoints[k]).head<2>());
    }
  }
  double extent = 0.0;
  for (size_t i = 0; i < points.size(); ++i) {
    for (size_t j = i + 1; j < points.size(); ++j) {
      extent = std::max(extent, (points[i] - points[j]).norm());
    }
  }
  return extent;
}

// Angle between the two thighs (hip → knee).
double SplitAngle(const BodySample& sample) {
  const Eigen::Vector3d left = sample.at(Keypoint::kLeftKnee) - sample.at(Keypoint::kLeftHip);
  const Eigen::Vector3d right = sample.at(Keypoint::kRightKnee) - sample.at(Keypoint::kRightHip);
  if (left.norm() < 1e-9 || right.norm() < 1e-9) return 0.0;
  return std::atan2(left.cross(right).norm(), left.dot(right));
}

}  // namespace

void JumpMetricsOptions::Check() const {
  CheckOption(gravity_mps2 > 0.0, "gravity_mps2", gravity_mps2, "gravity_mps2 > 0");
  CheckOption(min_flight_time_s >= 0.0, "min_flight_time_s", min_flight_time_s,
              "min_flight_time_s >= 0");
  CheckOption(min_flight_frames >= 2, "min_flight_frames", min_flight_frames,
              "min_flight_frames >= 2");
  CheckOption(liftoff_min_clearance_m > 0.0, "liftoff_min_clearance_m", liftoff_min_clearance_m,
              "liftoff_min_clearance_m > 0");
  CheckOption(liftoff_max_clearance_m > liftoff_min_clearance_m, "liftoff_max_clearance_m",
              liftoff_max_clearance_m, "liftoff_max_clearance_m > liftoff_min_clearance_m");
  CheckOption(instant_extrapolation_order >= -1 && instant_extrapolation_order <= 2,
              "instant_extrapolation_order", instant_extrapolation_order,
              "-1 <= instant_extrapolation_order <= 2");
  CheckOption(instant_search_frames >= 1, "instant_search_frames", instant_search_frames,
              "instant_search_frames >= 1");
}

std::vector<JumpMetrics> MeasureJumps(const BodySeries& series, const FootContactSeries& contact,
                                      const JumpMetricsOptions& options) {
  options.Check();
  const int num_frames = series.size();
  CheckOption(static_cast<int>(contact.frames.size()) == num_frames, "contact.frames.size()",
              static_cast<double>(contact.frames.size()),
              "contact.frames.size() == number of frames = " + std::to_string(num_frames));
  std::vector<FrameState> state(num_frames, FrameState::kLost);
  for (int f = 0; f < num_frames; ++f) {
    if (contact.frames[f].valid) {
      state[f] = contact.frames[f].any() ? FrameState::kContact : FrameState::kAir;
    }
  }
  const double g = options.gravity_mps2;
  std::vector<JumpMetrics> jumps;
  int previous_landing = -1;
  int f = 0;
  while (f < num_frames) {
    // A candidate flight: contact at `a`, then air or lost frames, contact at `b`.
    if (state[f] != FrameState::kContact || f + 1 >= num_frames ||
        state[f + 1] == FrameState::kContact) {
      ++f;
      continue;
    }
    const int a = f;
    int b = a + 1;
    while (b < num_frames && state[b] != FrameState::kContact) ++b;
    f = b;
    if (b >= num_frames) break;  // the series ends in the air: no landing to measure

    // Fit frames: airborne by height, not merely by foot speed.
    std::vector<int> air_frames, fit_frames;
    for (int k = a + 1; k < b; ++k) {
      if (state[k] != FrameState::kAir) continue;
      air_frames.push_back(k);
      const FootContact& c = contact.frames[k];
      if (std::min(c.left_clearance_m, c.right_clearance_m) >= contact.clearance_threshold_m) {
        fit_frames.push_back(k);
      }
    }
    if (static_cast<int>(fit_frames.size()) < options.min_flight_frames) fit_frames = air_frames;
    if (static_cast<int>(fit_frames.size()) < options.min_flight_frames) continue;
    std::vector<double> times;
    std::vector<Eigen::Vector3d> positions;
    for (const int k : fit_frames) {
      times.push_back(series.samples[k].time_s);
      positions.push_back(series.samples[k].com_in_world);
    }
    JumpMetrics jump;
    jump.flight_fit = FitBallistic(times, positions, g);
    jump.num_fit_frames = static_cast<int>(fit_frames.size());
    const BallisticFit& fit = jump.flight_fit;

    // Sub-frame instants.
    const int search = options.instant_search_frames;
    std::optional<double> takeoff_instant, landing_instant;
    if (options.instant_extrapolation_order >= 0) {
      takeoff_instant =
          ExtrapolatedInstant(series, contact, fit, a, a + 1, b - 1, true, options);
      landing_instant =
          ExtrapolatedInstant(series, contact, fit, b, a + 1, b - 1, false, options);
    }
    if (!takeoff_instant) {
      takeoff_instant = ParabolaInstant(series, contact, fit, a - search + 1,
                                        fit_frames.front() + search - 1, true, options);
    }
    if (!landing_instant) {
      landing_instant = ParabolaInstant(series, contact, fit, fit_frames.back() - search + 1,
                                        b + search - 1, false, options);
    }
    jump.takeoff_method =
        takeoff_instant ? InstantMethod::kFlightParabola : InstantMethod::kThresholdCrossing;
    jump.landing_method =
        landing_instant ? InstantMethod::kFlightParabola : InstantMethod::kThresholdCrossing;
    const int lower = std::max(a - search, previous_landing + 1);
    double takeoff_time = takeoff_instant ? *takeoff_instant
                                          : ThresholdInstant(series, contact, a - search,
                                                             fit_frames.front(), true, options);
    takeoff_time = std::clamp(takeoff_time, series.samples[std::max(lower, 0)].time_s,
                              series.samples[fit_frames.front()].time_s);
    double landing_time = landing_instant ? *landing_instant
                                          : ThresholdInstant(series, contact, fit_frames.back(),
                                                             b + search, false, options);
    landing_time = std::clamp(landing_time, series.samples[fit_frames.back()].time_s,
                              series.samples[std::min(b + search, num_frames - 1)].time_s);
    jump.takeoff_time_s = takeoff_time;
    jump.landing_time_s = landing_time;
    jump.flight_time_s = landing_time - takeoff_time;
    if (jump.flight_time_s < options.min_flight_time_s) continue;

    constexpr double kTimeEpsilonS = 1e-9;
    jump.takeoff_frame = std::max(lower, 0);
    for (int k = std::max(lower, 0); k < num_frames; ++k) {
      if (series.samples[k].time_s <= takeoff_time + kTimeEpsilonS)
        jump.takeoff_frame = k;
      else
        break;
    }
    jump.landing_frame = b;
    for (int k = fit_frames.back(); k < num_frames; ++k) {
      if (series.samples[k].time_s >= landing_time - kTimeEpsilonS) {
        jump.landing_frame = k;
        break;
      }
    }

    // Kinematics from the fit.
    jump.takeoff_velocity_mps = fit.VelocityAt(takeoff_time);
    jump.takeoff_speed_mps = jump.takeoff_velocity_mps.norm();
    const double horizontal_speed = jump.takeoff_velocity_mps.head<2>().norm();
    jump.takeoff_angle_rad = std::atan2(jump.takeoff_velocity_mps.z(), horizontal_speed);
    jump.takeoff_com_in_world = fit.PositionAt(takeoff_time);
    jump.landing_com_in_world = fit.PositionAt(landing_time);
    const double vz = jump.takeoff_velocity_mps.z();
    jump.height_m = vz > 0.0 ? vz * vz / (2.0 * g) : 0.0;
    jump.com_peak_height_m = jump.takeoff_com_in_world.z() + jump.height_m;
    jump.height_from_flight_time_m = g * jump.flight_time_s * jump.flight_time_s / 8.0;
    jump.distance_m = horizontal_speed * jump.flight_time_s;

    // Lost frames, rotation, split, base of support.
    for (int k = jump.takeoff_frame; k <= jump.landing_frame; ++k) {
      if (!series.samples[k].valid) ++jump.num_lost_flight_frames;
    }
    jump.rests_on_lost_frames = jump.num_lost_flight_frames > 0;
    const FlightRotation rotation =
        MeasureFlightRotation(series, jump.takeoff_frame, jump.landing_frame);
    jump.somersault_rad = rotation.somersault_rad;
    jump.twist_rad = rotation.twist_rad;
    for (int k = jump.takeoff_frame + 1; k < jump.landing_frame; ++k) {
      if (series.samples[k].valid) {
        jump.max_split_rad = std::max(jump.max_split_rad, SplitAngle(series.samples[k]));
      }
    }
    for (int k = jump.takeoff_frame; k >= std::max(lower, 0); --k) {
      if (series.samples[k].valid) {
        jump.base_of_support_at_takeoff_m = BaseOfSupport(series.samples[k], contact);
        break;
      }
    }
    previous_landing = jump.landing_frame;
    jumps.push_back(jump);
  }
  return jumps;
}

}  // namespace takeoff
