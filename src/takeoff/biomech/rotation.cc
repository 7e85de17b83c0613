#include "takeoff/biomech/rotation.h"

#include <vector>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "takeoff/core/check.h"

namespace takeoff {
namespace {

double UnwrapNear(double angle, double reference) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  return angle + kTwoPi * std::round((reference - angle) / kTwoPi);
}

}  // namespace

SomersaultTiltTwist DecomposeSomersaultTiltTwist(const Eigen::Matrix3d& m) {
  // Third column: Ry(s) Rx(t) e_z = (cos t sin s, -sin t, cos t cos s).
  // Second row:   e_y' Rx(t) Rz(w) = (cos t sin w, cos t cos w, -sin t).
  SomersaultTiltTwist angles;
  angles.tilt_rad = std::asin(std::clamp(-m(1, 2), -1.0, 1.0));
  angles.somersault_rad = std::atan2(m(0, 2), m(2, 2));
  angles.twist_rad = std::atan2(m(1, 0), m(1, 1));
  return angles;
}

Eigen::Matrix3d WorldFromSomersaultReference(const Eigen::Quaterniond& world_from_body) {
  const Eigen::Matrix3d r = world_from_body.toRotationMatrix();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d lateral = r.col(1);
  lateral.z() = 0.0;
  Eigen::Matrix3d world_from_reference;
  if (lateral.norm() > 1e-6) {
    lateral.normalize();
    world_from_reference << lateral.cross(up), lateral, up;
  } else {
    Eigen::Vector3d forward = r.col(0);
    forward.z() = 0.0;
    if (forward.norm() < 1e-6) forward = Eigen::Vector3d::UnitX();
    forward.normalize();
    world_from_reference << forward, up.cross(forward), up;
  }
  return world_from_reference;
}

FlightRotation MeasureFlightRotation(const BodySeries& series, int first_frame, int last_frame,
                                     std::optional<double> start_time_s,
                                     std::optional<double> end_time_s) {
  // Frames spanned by the rate that carries the end angles to the instants:
  // two frame intervals halve the noise of one.
  constexpr size_t kRateSpan = 2;
  FlightRotation result;
  first_frame = std::max(first_frame, 0);
  last_frame = std::min(last_frame, series.size() - 1);
  std::optional<Eigen::Matrix3d> reference_from_world;
  struct Angles {
    double time_s, somersault_rad, twist_rad;
  };
  std::vector<Angles> head, tail;  // the first and the last kRateSpan + 1 used frames
  std::optional<SomersaultTiltTwist> last;
  int first_used = -1;
  int last_used = -1;
  for (int f = first_frame; f <= last_frame; ++f) {
    const BodySample& sample = series.samples[f];
    if (!sample.valid) continue;
    const std::optional<Eigen::Quaterniond> world_from_body = WorldFromBody(sample);
    if (!world_from_body) continue;
    if (!reference_from_world) {
      reference_from_world = WorldFromSomersaultReference(*world_from_body).transpose();
    }
    SomersaultTiltTwist angles =
        DecomposeSomersaultTiltTwist(*reference_from_world * world_from_body->toRotationMatrix());
    if (last) {
      angles.somersault_rad = UnwrapNear(angles.somersault_rad, last->somersault_rad);
      angles.twist_rad = UnwrapNear(angles.twist_rad, last->twist_rad);
    } else {
      first_used = f;
    }
    const Angles row{sample.time_s, angles.somersault_rad, angles.twist_rad};
    if (head.size() <= kRateSpan) head.push_back(row);
    tail.push_back(row);
    if (tail.size() > kRateSpan + 1) tail.erase(tail.begin());
    result.max_abs_tilt_rad = std::max(result.max_abs_tilt_rad, std::abs(angles.tilt_rad));
    last = angles;
    last_used = f;
    ++result.num_frames_used;
  }
  if (head.empty()) return result;
  // The angles at `time` from the end rows `rows`, `at` the end row used.
  auto carried = [](const std::vector<Angles>& rows, const Angles& at, std::optional<double> time) {
    Angles out = at;
    if (!time || rows.size() < 2) return out;
    const Angles& p = rows.front();
    const Angles& q = rows.back();
    if (q.time_s <= p.time_s) return out;
    const double dt = *time - at.time_s;
    out.somersault_rad += dt * (q.somersault_rad - p.somersault_rad) / (q.time_s - p.time_s);
    out.twist_rad += dt * (q.twist_rad - p.twist_rad) / (q.time_s - p.time_s);
    return out;
  };
  const Angles start = carried(head, head.front(), start_time_s);
  const Angles end = carried(tail, tail.back(), end_time_s);
  result.somersault_rad = -(end.somersault_rad - start.somersault_rad);
  result.twist_rad = end.twist_rad - start.twist_rad;
  result.complete = first_used == first_frame && last_used == last_frame;
  return result;
}

}  // namespace takeoff
