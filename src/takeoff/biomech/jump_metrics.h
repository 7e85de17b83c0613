#pragma once

// Jumps found in a body series and their metrics: every field of the `jumps`
// entry of docs/formats.md except the skill (which recognize/ decides) and
// the what-if table (what_if.h). Definitions and formulas:
// docs/biomechanics.md.
//
// A flight is a run of frames without foot contact (lost frames inside it
// bridge it) between two frames with contact. Its centre-of-mass samples
// are fitted with a ballistic trajectory (ballistic.h) over the frames that
// are clearly airborne (feet above the contact threshold). The sub-frame
// take-off instant is where the fitted trajectory had risen, since leaving
// the floor, by the foot clearance seen at the first airborne frames (the
// feet move with the body in the first instants of flight): for each such
// frame j with clearance c_j the instant t solves z(t) = z(t_j) − c_j on the
// rising branch, and the median over frames is kept. The landing instant is
// the mirror image on the falling branch. When no frame qualifies, the
// instant is interpolated where the foot clearance crosses
// `liftoff_min_clearance_m` between the last contact and first airborne
// frame. takeoff_frame is then the last frame at or before the take-off
// instant and landing_frame the first frame at or after the landing instant.

#include <Eigen/Core>
#include <vector>

#include "takeoff/biomech/ballistic.h"
#include "takeoff/biomech/contact.h"
#include "takeoff/motion/body_sample.h"

namespace takeoff {

// How a take-off or landing instant was found.
enum class InstantMethod {
  kFlightParabola,     // from the fitted trajectory and the feet's clearance
  kThresholdCrossing,  // interpolated crossing of the clearance threshold
};

// Options of MeasureJumps().
struct JumpMetricsOptions {
  double gravity_mps2 = kStandardGravityMps2;  // g, fixed in the fit; > 0
  double min_flight_time_s = 0.1;              // shorter flights are not jumps (noise); >= 0
  int min_flight_frames = 3;                   // valid airborne frames needed for the fit; >= 2
  double liftoff_min_clearance_m = 0.025;      // foot clearance that proves a foot is off; > 0
  double liftoff_max_clearance_m = 0.15;       // beyond it the feet no longer move with the COM
  int instant_search_frames = 3;  // frames searched either side of the contact edge; >= 1
  // Degree of the extrapolation of each foot point's height relative to the
  // fitted COM back to the floor (ExtrapolatedInstant, docs/biomechanics.md);
  // -1: only the rigid-feet rule. In [-1, 2].
  int instant_extrapolation_order = 0;
  void Check() const;             // throws InvalidOptions naming the field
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
  BallisticFit flight_fit;                                         // the fitted trajectory
  int num_fit_frames = 0;                                          // frames the fit used
  int num_lost_flight_frames = 0;     // lost frames in [takeoff_frame, landing_frame]
  bool rests_on_lost_frames = false;  // num_lost_flight_frames > 0: read with care
  InstantMethod takeoff_method = InstantMethod::kFlightParabola;  // how takeoff_time_s was found
  InstantMethod landing_method = InstantMethod::kFlightParabola;  // how landing_time_s was found
};

// Finds the flights in `series` and measures them, in time order.
// `contact` comes from DetectFootContact() on the same series. Throws
// InvalidOptions on bad options or when contact and series differ in length.
std::vector<JumpMetrics> MeasureJumps(const BodySeries& series, const FootContactSeries& contact,
                                      const JumpMetricsOptions& options);

}  // namespace takeoff
