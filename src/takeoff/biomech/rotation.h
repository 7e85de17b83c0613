#pragma once

// Somersault and twist of the body during a flight.
//
// Decomposition (after Yeadon 1990, "The simulation of aerial movement — I.
// The determination of orientation angles from film data", J Biomech
// 23(1):59-66): the orientation of the trunk frame (x forward, y left, z up
// the trunk) relative to a reference frame fixed at the first frame is
//   reference_from_body = Ry(s) · Rx(tilt) · Rz(w)
// where the reference frame has its y axis along the body's lateral axis at
// the first frame made horizontal, z vertical and x = y × z. So s is the
// somersault about a fixed horizontal lateral axis, tilt the lean of the
// longitudinal axis out of the somersault plane, and w the twist about the
// body's own longitudinal axis. s and w are unwrapped frame by frame (the
// body must turn less than 180° between two used frames) and their changes
// from the first to the last frame are reported. Signs: positive somersault
// is backward (a rotation about the athlete's right, i.e. -s), positive twist
// is to the athlete's left (+w, right-handed about the upward trunk axis).
// The decomposition is singular at tilt = ±90°, which human saltos avoid.

#include <optional>

#include "takeoff/motion/body_sample.h"

namespace takeoff {

// Somersault, tilt and twist angles of a body orientation, radians.
struct SomersaultTiltTwist {
  double somersault_rad = 0.0;  // s, about the reference lateral axis (+ = forward)
  double tilt_rad = 0.0;        // about the intermediate forward axis, in [-π/2, π/2]
  double twist_rad = 0.0;       // w, about the body's longitudinal axis (+ = to the left)
};

// Decomposes reference_from_body = Ry(s) Rx(tilt) Rz(w).
SomersaultTiltTwist DecomposeSomersaultTiltTwist(const Eigen::Matrix3d& reference_from_body);

// The reference frame of the decomposition for a body at `world_from_body`:
// y = its lateral axis made horizontal, z = world up, x = y × z. When the
// lateral axis is vertical, the forward axis made horizontal defines x.
Eigen::Matrix3d WorldFromSomersaultReference(const Eigen::Quaterniond& world_from_body);

// Rotation over frames [first_frame, last_frame] of a series.
struct FlightRotation {
  double somersault_rad = 0.0;    // signed, + = backward
  double twist_rad = 0.0;         // signed, + = to the athlete's left
  double max_abs_tilt_rad = 0.0;  // largest |tilt| seen
  int num_frames_used = 0;        // valid frames with an orientation
  bool complete = false;          // both end frames were usable
};

// Measures the somersault and twist between the first and last usable frame
// of [first_frame, last_frame]; frames without an orientation are skipped.
// With `start_time_s` / `end_time_s` (the sub-frame take-off and landing
// instants, just outside the airborne frames), the angles are carried from
// the first and last used frames to those instants at the rate between the
// two nearest used frames (the angular velocity is nearly constant over a
// fraction of a frame in flight).
FlightRotation MeasureFlightRotation(const BodySeries& series, int first_frame, int last_frame,
                                     std::optional<double> start_time_s = std::nullopt,
                                     std::optional<double> end_time_s = std::nullopt);

}  // namespace takeoff
