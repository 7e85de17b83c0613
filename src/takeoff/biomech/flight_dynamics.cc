#include "takeoff/biomech/flight_dynamics.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "takeoff/biomech/jump_metrics.h"
#include "takeoff/biomech/rotation.h"

namespace takeoff {

double IntegratePiecewiseLinear(const std::vector<double>& times, const std::vector<double>& values,
                                double t0, double t1) {
  const size_t n = times.size();
  if (n == 0 || !(t1 > t0)) return 0.0;
  // The interpolant at t.
  auto value_at = [&](double t) {
    if (t <= times.front()) return values.front();
    if (t >= times.back()) return values.back();
    const size_t i = std::upper_bound(times.begin(), times.end(), t) - times.begin();
    const double w = (t - times[i - 1]) / (times[i] - times[i - 1]);
    return (1.0 - w) * values[i - 1] + w * values[i];
  };
  // Breakpoints inside (t0, t1), then trapezoids (exact for the interpolant).
  double integral = 0.0;
  double previous_t = t0;
  double previous_v = value_at(t0);
  for (size_t i = 0; i < n; ++i) {
    if (times[i] <= t0) continue;
    if (times[i] >= t1) break;
    integral += 0.5 * (previous_v + values[i]) * (times[i] - previous_t);
    previous_t = times[i];
    previous_v = values[i];
  }
  integral += 0.5 * (previous_v + value_at(t1)) * (t1 - previous_t);
  return integral;
}

FlightDynamics AnalyzeFlightDynamics(const BodySeries& series, const JumpMetrics& jump,
                                     const KeypointMassModel& model) {
  FlightDynamics result;
  const int first = std::max(jump.takeoff_frame, 0);
  const int last = std::min(jump.landing_frame, series.size() - 1);
  // Somersault axis: the reference of rotation.h at the first airborne frame.
  bool have_axis = false;
  for (int f = first + 1; f < last && !have_axis; ++f) {
    if (!series.samples[f].valid) continue;
    if (const auto world_from_body = WorldFromBody(series.samples[f])) {
      result.somersault_axis = WorldFromSomersaultReference(*world_from_body).col(1);
      have_axis = true;
    }
  }
  if (!have_axis) return result;
  const Eigen::Vector3d axis = result.somersault_axis;

  // Arcs: [take-off, first hand down], [hand up, next hand down], …, [hand up, landing].
  struct Interval {
    double from_s, to_s;
  };
  std::vector<Interval> arcs;
  double from = jump.takeoff_time_s;
  for (const HandSupport& support : jump.hand_supports) {
    arcs.push_back({from, support.down_time_s});
    from = support.up_time_s;
  }
  arcs.push_back({from, jump.landing_time_s});

  std::vector<double> all_pairs;  // L_s of every pair, for the spread
  double total_inverse = 0.0, total_inertia = 0.0, total_time = 0.0;
  bool first_arc = true;
  for (const Interval& arc : arcs) {
    // Airborne frames of the arc.
    std::vector<int> frames;
    for (int f = first; f <= last; ++f) {
      const BodySample& s = series.samples[f];
      if (s.valid && s.time_s > arc.from_s && s.time_s < arc.to_s) frames.push_back(f);
    }
    std::vector<double> times, inverse, inertia;
    for (const int f : frames) {
      const BodyInertia body = model.Inertia(series.samples[f]);
      if (!body.valid) continue;
      const double moment = body.MomentAbout(axis);
      if (!(moment > 0.0)) continue;
      times.push_back(series.samples[f].time_s);
      inverse.push_back(1.0 / moment);
      inertia.push_back(moment);
    }
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int pairs = 0;
    for (size_t i = 0; i + 1 < frames.size(); ++i) {
      const std::optional<Eigen::Vector3d> momentum =
          model.AngularMomentum(series.samples[frames[i]], series.samples[frames[i + 1]]);
      if (!momentum) continue;
      sum += *momentum;
      if (first_arc) all_pairs.push_back(-momentum->dot(axis));
      ++pairs;
    }
    if (pairs == 0 || times.empty()) {
      first_arc = false;
      continue;
    }
    const Eigen::Vector3d momentum = sum / pairs;
    const double about_axis = -momentum.dot(axis);  // + = backward (about the athlete's right)
    const double integral = IntegratePiecewiseLinear(times, inverse, arc.from_s, arc.to_s);
    result.predicted_somersault_rad += about_axis * integral;
    total_inverse += integral;
    total_inertia += IntegratePiecewiseLinear(times, inertia, arc.from_s, arc.to_s);
    total_time += arc.to_s - arc.from_s;
    result.num_pairs += pairs;
    if (first_arc) {
      result.angular_momentum = momentum;
      result.somersault_angular_momentum = about_axis;
      result.valid = true;
    }
    first_arc = false;
  }
  if (!result.valid) return result;
  // The turn on the hands, measured.
  for (const HandSupport& support : jump.hand_supports) {
    const FlightRotation on_hands = MeasureFlightRotation(
        series, support.first_frame - 1, support.last_frame + 1, support.down_time_s,
        support.up_time_s);
    result.hand_somersault_rad += on_hands.somersault_rad;
  }
  result.predicted_somersault_rad += result.hand_somersault_rad;
  if (total_time > 0.0) {
    result.mean_inverse_inertia = total_inverse / total_time;
    result.mean_inertia = total_inertia / total_time;
  }
  if (all_pairs.size() > 1) {
    double mean = 0.0;
    for (const double v : all_pairs) mean += v;
    mean /= all_pairs.size();
    double variance = 0.0;
    for (const double v : all_pairs) variance += (v - mean) * (v - mean);
    result.angular_momentum_spread = std::sqrt(variance / (all_pairs.size() - 1));
  }
  result.measured_minus_predicted_rad = jump.somersault_rad - result.predicted_somersault_rad;
  if (const std::optional<SegmentLengths> lengths = MedianSegmentLengths(series, first, last)) {
    for (int k = 0; k < kNumFlightShapes; ++k) {
      const BodyInertia shape = model.Inertia(FlightShapePose(static_cast<FlightShape>(k), *lengths));
      result.shape_inertia[k] = shape.valid ? shape.MomentAbout(Eigen::Vector3d::UnitY()) : 0.0;
    }
  }
  return result;
}

}  // namespace takeoff
