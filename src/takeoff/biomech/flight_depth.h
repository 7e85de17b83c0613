#pragma once

// The flight's COM depth from the camera and the stance, not from the
// tracked depth in the air (docs/biomechanics.md, "Depth from the stance").
//
// A single camera sees where the COM is in the image far better than how far
// away it is: a tracker's COM lies close to its true camera ray, but it may
// drift along that ray by tens of centimetres during a flight (a tucked body
// looks smaller). In free flight every linear coordinate of the COM is a
// straight line in time, the world y (the camera's ground-plane viewing
// direction, docs/formats.md) too; and on the floor, before the take-off and
// after the landing, the body is slow and seen over many frames, whose median
// depth is steadier than any single airborne frame's. So y(t) is taken as the
// line from the stance's median COM y at the take-off instant to that at the
// landing instant, and each airborne frame's COM is moved along its camera
// ray (through the optical centre) to that y: its image position is kept,
// its depth replaced.
//
// Used by MeasureJumps() for noisy (tracked) poses when the camera is known
// (JumpMetricsOptions::camera_centre_m); truth poses never take this path.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "takeoff/biomech/contact.h"
#include "takeoff/motion/body_sample.h"

namespace takeoff {

// Options of StanceDepthLine().
struct StanceDepthOptions {
  // Contact frames within this time before the take-off instant (after the
  // landing instant) give the stance depth at that end, seconds; > 0.
  double window_s = 0.6;
  int min_frames = 2;  // contact frames needed at each end; >= 1
  void Check() const;  // throws InvalidOptions naming the field
};

// World y of the COM along a flight: y(t) = takeoff_y + (landing_y -
// takeoff_y) (t - takeoff_time_s) / (landing_time_s - takeoff_time_s).
struct DepthLine {
  double takeoff_time_s = 0.0;
  double landing_time_s = 1.0;
  double takeoff_y_m = 0.0;
  double landing_y_m = 0.0;
  int num_takeoff_frames = 0;  // stance frames behind each end
  int num_landing_frames = 0;
  // y at time t (extrapolated beyond the ends).
  double At(double t) const;
};

// The depth line of a flight from `takeoff_time_s` to `landing_time_s`: the
// median COM y over the valid frames with a foot down in
// [takeoff − window, takeoff] whose index is >= `first_frame`, and in
// [landing, landing + window] whose index is <= `last_frame`. nullopt when
// either end has fewer than `min_frames` such frames or the instants are not
// in order. Throws InvalidOptions on bad options or when contact and series
// differ in length.
std::optional<DepthLine> StanceDepthLine(const BodySeries& series,
                                         const FootContactSeries& contact,
                                         double takeoff_time_s, double landing_time_s,
                                         int first_frame, int last_frame,
                                         const StanceDepthOptions& options);

// `point_in_world` moved along its ray from `camera_centre_in_world` to
// world y = `y_m`, i.e. the point that projects to the same pixel at that
// depth. nullopt when the point does not lie at least 0.1 m in front of the
// centre along world y (the ray would not reach y_m in front of the camera),
// or when `y_m` is not at least 0.1 m in front either.
std::optional<Eigen::Vector3d> OnRayAtDepth(const Eigen::Vector3d& camera_centre_in_world,
                                            const Eigen::Vector3d& point_in_world, double y_m);

}  // namespace takeoff
