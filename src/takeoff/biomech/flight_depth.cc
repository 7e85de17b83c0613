#include "takeoff/biomech/flight_depth.h"

#include <algorithm>
#include <string>

#include "takeoff/core/error.h"
#include "takeoff/core/statistics.h"

namespace takeoff {
namespace {

constexpr double kMinAheadM = 0.1;  // a point this close to the camera plane has no usable ray

}  // namespace

void StanceDepthOptions::Check() const {
  CheckOption(window_s > 0.0, "window_s", window_s, "window_s > 0");
  CheckOption(min_frames >= 1, "min_frames", min_frames, "min_frames >= 1");
}

double DepthLine::At(double t) const {
  const double span = landing_time_s - takeoff_time_s;
  return takeoff_y_m + (landing_y_m - takeoff_y_m) * (t - takeoff_time_s) / span;
}

std::optional<DepthLine> StanceDepthLine(const BodySeries& series,
                                         const FootContactSeries& contact,
                                         double takeoff_time_s, double landing_time_s,
                                         int first_frame, int last_frame,
                                         const StanceDepthOptions& options) {
  options.Check();
  const int n = series.size();
  CheckOption(static_cast<int>(contact.frames.size()) == n, "contact.frames.size()",
              static_cast<double>(contact.frames.size()),
              "contact.frames.size() == number of frames = " + std::to_string(n));
  if (!(landing_time_s > takeoff_time_s)) return std::nullopt;
  constexpr double kEpsilonS = 1e-9;
  std::vector<double> before, after;
  for (int k = std::max(first_frame, 0); k <= std::min(last_frame, n - 1); ++k) {
    const BodySample& s = series.samples[k];
    if (!s.valid || !contact.frames[k].valid || !contact.frames[k].any()) continue;
    if (s.time_s <= takeoff_time_s + kEpsilonS &&
        s.time_s >= takeoff_time_s - options.window_s - kEpsilonS) {
      before.push_back(s.com_in_world.y());
    }
    if (s.time_s >= landing_time_s - kEpsilonS &&
        s.time_s <= landing_time_s + options.window_s + kEpsilonS) {
      after.push_back(s.com_in_world.y());
    }
  }
  if (static_cast<int>(before.size()) < options.min_frames ||
      static_cast<int>(after.size()) < options.min_frames) {
    return std::nullopt;
  }
  DepthLine line;
  line.takeoff_time_s = takeoff_time_s;
  line.landing_time_s = landing_time_s;
  line.num_takeoff_frames = static_cast<int>(before.size());
  line.num_landing_frames = static_cast<int>(after.size());
  line.takeoff_y_m = Median(std::move(before));
  line.landing_y_m = Median(std::move(after));
  return line;
}

std::optional<Eigen::Vector3d> OnRayAtDepth(const Eigen::Vector3d& camera_centre_in_world,
                                            const Eigen::Vector3d& point_in_world, double y_m) {
  const Eigen::Vector3d ray = point_in_world - camera_centre_in_world;
  if (!(ray.y() >= kMinAheadM) || !(y_m - camera_centre_in_world.y() >= kMinAheadM)) {
    return std::nullopt;
  }
  const double scale = (y_m - camera_centre_in_world.y()) / ray.y();
  return Eigen::Vector3d(camera_centre_in_world + scale * ray);
}

}  // namespace takeoff
