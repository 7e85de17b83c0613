#pragma once

// Jumps found in a body series and their metrics: every field of the `jumps`
// entry of docs/formats.md except the skill (which recognize/ decides) and
// the what-if table (what_if.h). Definitions and formulas:
// docs/biomechanics.md.
//
// A flight is a run of frames without foot contact (lost frames inside it
// bridge it) between two frames with contact: one jump, from the feet
// leaving the floor to the feet touching it again (formats.md). Where the
// hands support the body inside it (a flic-flac), the flight is two or more
// ballistic arcs, each fitted on its own (ballistic.h) over its frames that
// are clearly airborne; the take-off is measured on the first arc and the
// landing on the last.
//
// Sub-frame instants come from the kink in a foot keypoint's height where
// it leaves the floor: on the floor it follows its support (height and
// slope at the last contact frame), in the air the fitted COM plus the
// keypoint's offset from it at the first airborne frame; the take-off is
// where the two branches cross, for the lower keypoint of each foot on the
// floor, the later of the two feet (KinkInstant in jump_metrics.cc,
// docs/biomechanics.md). The landing is the mirror image, the earlier foot.
// When no foot gives a crossing, the instant is interpolated where the foot
// clearance crosses `liftoff_min_clearance_m`. takeoff_frame is then the
// last frame at or before the take-off instant and landing_frame the first
// frame at or after the landing instant. Hand supports get their instants
// the same way from the wrists.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "takeoff/biomech/ballistic.h"
#include "takeoff/biomech/body_inertia.h"
#include "takeoff/biomech/com_flight.h"
#include "takeoff/biomech/contact.h"
#include "takeoff/biomech/flight_dynamics.h"
#include "takeoff/biomech/flight_depth.h"
#include "takeoff/motion/body_sample.h"

namespace takeoff {

// How a take-off or landing instant was found.
enum class InstantMethod {
  kFlightParabola,     // from the fitted trajectory and the feet's clearance
  kThresholdCrossing,  // interpolated crossing of the clearance threshold
  kComDeparture,       // noisy poses: where the COM leaves free fall (feet disagree)
  kComKink,            // noisy poses: where the COM's stance meets its flight (com_flight.h)
};

// Options of MeasureJumps().
struct JumpMetricsOptions {
  double gravity_mps2 = kStandardGravityMps2;  // g, fixed in the fit; > 0
  double min_flight_time_s = 0.1;              // shorter flights are not jumps (noise); >= 0
  int min_flight_frames = 3;                   // valid airborne frames needed for the fit; >= 2
  double liftoff_min_clearance_m = 0.025;      // foot clearance that proves a foot is off; > 0
  double liftoff_max_clearance_m = 0.15;       // noisy poses: beyond it the feet no longer move with the COM
  int instant_search_frames = 3;  // frames searched either side of the contact edge; >= 1
  // A keypoint within this of its support line (its height and slope on the
  // floor carried over one frame) is still on its support; >= 0.
  double support_tolerance_m = 0.003;
  // Noisy poses (tracked; foot keypoints noisier than `support_tolerance_m`
  // allows): the instants come from the COM (com_flight.h), sought this
  // far either side of the feet's contact edge; > 0.
  double com_search_time_s = 0.15;
  bool com_instants = true;  // false: noisy poses too take the feet's instants (older rule)
  ComFlightOptions com_flight;  // the COM's stance and flight model
  // The COM marks an instant only where the floor's push (or catch) ends
  // abruptly: a velocity jump between its stance branch and the flight's
  // parabola that lowers the robust cost by more than this (σ² units, a
  // likelihood ratio: 4.5 = 3 σ for one parameter; com_flight.h). A smooth
  // take-off, whose velocity is continuous and only the acceleration jumps,
  // departs by (a + g) Δt²/2, a few millimetres a frame: the COM cannot
  // place it within a frame, and the feet's instant is kept; >= 0.
  double min_kink_gain = 4.5;
  // A flight is physical only if its COM falls freely: a candidate whose
  // COM's fitted vertical acceleration (free, robust) is below
  // `min_fall_fraction` of g and more than 3 standard errors from g (so the
  // frames can tell) is a foot lift on the floor, not a jump; in [0, 1].
  double min_fall_fraction = 0.5;
  BodyInertiaOptions body;  // the athlete's mass and sex, for the rotation dynamics
  // The optical centre (world frame, metres) of the camera that filmed the
  // poses, when known. Noisy poses only: the flight's COM depth (world y) is
  // then the line between the stance's median depths at the take-off and the
  // landing, each airborne COM moved along its camera ray to it before the
  // fits (flight_depth.h); unset, or when a stance end has too few frames,
  // the tracked depth is fitted as it is.
  std::optional<Eigen::Vector3d> camera_centre_m;
  StanceDepthOptions stance_depth;  // the stance frames that give the depth
  // Honest numbers: a jump is flagged low_confidence when a frame it rests on
  // ([takeoff_frame, landing_frame]) is lost or has a confidence below
  // `min_frame_confidence`, when its COM lies further than
  // `max_fit_residual_m` (RMS) from the ballistic fit, when a take-off or
  // landing instant came from the threshold fallback. (Whether the angular
  // momentum stays constant in flight is the rotation's own check:
  // FlightDynamics::angular_momentum_spread.)
  double min_frame_confidence = 0.5;         // in [0, 1]
  double max_fit_residual_m = 0.03;          // > 0
  void Check() const;             // throws InvalidOptions naming the field
};

// The hands on the floor inside a flight (a flic-flac's support).
struct HandSupport {
  int first_frame = -1;      // first frame with a hand down
  int last_frame = -1;       // last frame with a hand down
  double down_time_s = 0.0;  // sub-frame instant the first hand touches
  double up_time_s = 0.0;    // sub-frame instant the last hand leaves
};

// One jump. Frames are indices into the series; times in seconds of the
// series' clock; angles in radians (files use degrees: multiply by 180/π).
struct JumpMetrics {
  int start_frame = -1;         // first frame of the jump (crouch or push); set by LabelPhases()
  int takeoff_frame = -1;       // last frame with a foot on the floor before the flight
  int landing_frame = -1;       // first frame with a foot on the floor after it
  int end_frame = -1;           // last frame of the landing; set by LabelPhases()
  double takeoff_time_s = 0.0;  // sub-frame instant of leaving the floor
  double landing_time_s = 0.0;  // sub-frame instant of touching the floor
  double flight_time_s = 0.0;   // landing_time_s - takeoff_time_s
  Eigen::Vector3d takeoff_velocity_mps = Eigen::Vector3d::Zero();  // COM velocity at take-off
  double takeoff_speed_mps = 0.0;                                  // |takeoff_velocity_mps|
  double takeoff_angle_rad = 0.0;  // above the horizontal, in [-π/2, π/2]
  double height_m = 0.0;  // COM rise take-off → apex = v_z²/2g of the fit (0 if v_z <= 0)
  double height_from_flight_time_m = 0.0;  // g t²/8, t = flight_time_s
  double com_peak_height_m = 0.0;          // COM height above the floor at the apex of the fit
  double distance_m = 0.0;                 // horizontal COM displacement take-off → landing
  double somersault_rad = 0.0;             // + = backward; rotation.h
  double twist_rad = 0.0;                  // + = to the athlete's left; rotation.h
  double max_split_rad = 0.0;  // largest angle between the thighs (hip → knee) in flight
  double base_of_support_at_takeoff_m =
      0.0;  // extent of the foot points on the floor at takeoff_frame

  // Beyond formats.md.
  Eigen::Vector3d takeoff_com_in_world =
      Eigen::Vector3d::Zero();  // fitted COM at take-off (h0 = z)
  Eigen::Vector3d landing_com_in_world = Eigen::Vector3d::Zero();  // fitted COM at landing (h1 = z)
  BallisticFit flight_fit;    // the fitted trajectory of the (first) arc: the take-off's
  BallisticFit landing_fit;   // that of the last arc (the same as flight_fit but on the hands)
  std::vector<HandSupport> hand_supports;  // in time order; empty for a jump of one arc
  int num_fit_frames = 0;                  // airborne frames the arcs hold
  int num_lost_flight_frames = 0;     // lost frames in [takeoff_frame, landing_frame]
  bool rests_on_lost_frames = false;  // num_lost_flight_frames > 0: read with care
  InstantMethod takeoff_method = InstantMethod::kFlightParabola;  // how takeoff_time_s was found
  InstantMethod landing_method = InstantMethod::kFlightParabola;  // how landing_time_s was found
  FlightDynamics dynamics;  // angular momentum, flight inertia, predicted somersault
  // Honest numbers (JumpMetricsOptions): whether a metric rests on frames or
  // fits that cannot be trusted, the frames concerned (lost or below the
  // confidence floor, ascending) and one short reason per cause.
  bool low_confidence = false;
  std::vector<int> low_confidence_frames;
  std::vector<std::string> low_confidence_reasons;
};

// Finds the flights in `series` and measures them, in time order.
// `contact` comes from DetectFootContact() on the same series. Throws
// InvalidOptions on bad options or when contact and series differ in length.
std::vector<JumpMetrics> MeasureJumps(const BodySeries& series, const FootContactSeries& contact,
                                      const JumpMetricsOptions& options);

}  // namespace takeoff
