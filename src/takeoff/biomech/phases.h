#pragma once

// Phase of every frame (docs/formats.md `phase`), given the foot contact and
// the jumps found by MeasureJumps():
//   flight    frames strictly between a jump's takeoff_frame and landing_frame
//   takeoff   the push: after the lowest COM point before take-off, up to and
//             including takeoff_frame
//   crouch    the countermovement down to that lowest point (when it dips
//             more than `crouch_depth_m` below standing height): from where
//             the COM starts descending (faster than `rest_speed_mps`)
//   landing   from landing_frame until the COM, past its lowest point and
//             back within `crouch_depth_m` of standing height, comes to rest
//             (slower than `rest_speed_mps` vertically; or the next jump
//             begins, or `max_landing_time_s` passes)
//   approach  any other frame with a foot down and horizontal COM speed
//             above `approach_speed_mps`
//   stand     any other frame with a foot down
//   other     lost frames, and frames in the air that are not part of a jump
// Standing COM height is the median COM height over slow frames in contact.
// LabelPhases() also sets each jump's start_frame and end_frame.

#include <string_view>
#include <vector>

#include "takeoff/biomech/contact.h"
#include "takeoff/biomech/jump_metrics.h"
#include "takeoff/motion/body_sample.h"
#include "takeoff/motion/savitzky_golay.h"

namespace takeoff {

// Phase of one frame.
enum class Phase { kStand, kApproach, kCrouch, kTakeoff, kFlight, kLanding, kOther };

// The formats.md name of a phase ("stand", "approach", ...).
std::string_view PhaseName(Phase phase);

// Options of LabelPhases().
struct PhaseOptions {
  double approach_speed_mps = 0.6;  // horizontal COM speed that makes contact an approach; > 0
  double still_speed_mps = 0.15;    // vertical COM speed below which the COM is still; > 0
  double crouch_depth_m = 0.04;     // COM this far below standing height is low; > 0
  // The COM moving slower than this vertically between two frames is at
  // rest (crouch onset, end of landing); above the poses' noise / frame; > 0.
  double rest_speed_mps = 0.02;
  double max_crouch_time_s = 2.0;   // longest crouch + push searched before take-off; > 0
  double max_landing_time_s = 2.0;  // longest landing; > 0
  SavitzkyGolayFilter::Options smoothing = {.half_window = 3, .polynomial_order = 2};  // COM
  void Check() const;  // throws InvalidOptions naming the field
};

// Per-frame phases and the standing COM height they used.
struct PhaseLabels {
  std::vector<Phase> phases;           // one per frame
  double standing_com_height_m = 0.0;  // reference for crouch and landing
};

// Labels every frame and fills start_frame/end_frame of `jumps` (in time
// order, as MeasureJumps() returns them). Throws InvalidOptions on bad options.
PhaseLabels LabelPhases(const BodySeries& series, const FootContactSeries& contact,
                        std::vector<JumpMetrics>* jumps, const PhaseOptions& options);

}  // namespace takeoff
