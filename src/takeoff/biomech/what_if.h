#pragma once

// What-if analysis of a measured take-off: the outcome of the same take-off
// at other angles, the best angle for the jump's goal, and one sentence of
// advice. Free flight of the centre of mass from height h0 at take-off to h1
// at landing, air resistance neglected:
//   T(θ) = (v sinθ + sqrt(v² sin²θ + 2 g (h0 − h1))) / g     flight time
//   D(θ) = v cosθ · T(θ)                                     distance
//   H(θ) = (v sinθ)² / 2g                                    rise to apex
// With the speed held constant the distance is largest at
//   tan θ* = v / sqrt(v² + 2 g (h0 − h1))                    (45° for h0 = h1)
// and the height and flight time at 90°. Real athletes cannot keep their
// speed at steeper take-offs; the speed–angle trade-off model (Linthorne,
// Guzman & Bridgett 2005, J Sports Sci 23(7):703-712) is
//   v(θ) = v0 − k θ,  k = speed_loss_mps_per_rad, v0 = v_measured + k θ_measured
// and its optima are found numerically. docs/biomechanics.md states the
// model's limits.

#include <string>
#include <string_view>
#include <vector>

#include "takeoff/biomech/ballistic.h"
#include "takeoff/biomech/jump_metrics.h"

namespace takeoff {

// What a jump is for, which decides the advice.
enum class JumpGoal {
  kHeight,        // straight, tuck, pike, straddle jumps
  kDistance,      // standing_long_jump, split_leap
  kRotationTime,  // saltos and flic-flacs: time in the air to rotate
};

// The goal for a formats.md skill name (height for unknown names).
JumpGoal GoalForSkill(std::string_view skill);

// The measured take-off the analysis starts from.
struct TakeoffConditions {
  double speed_mps = 0.0;         // COM speed at take-off, v
  double angle_rad = 0.0;         // above the horizontal, θ
  double takeoff_height_m = 0.0;  // COM height at take-off, h0
  double landing_height_m = 0.0;  // COM height at landing, h1
};

// The take-off conditions of a measured jump.
TakeoffConditions TakeoffConditionsOf(const JumpMetrics& jump);

// Outcome of one take-off.
struct FlightOutcome {
  double angle_rad = 0.0;      // take-off angle
  double speed_mps = 0.0;      // take-off speed
  bool lands = false;          // the COM comes back down to h1 (false: h1 above the apex)
  double height_m = 0.0;       // COM rise from take-off to apex
  double distance_m = 0.0;     // horizontal COM displacement to landing (0 unless lands)
  double flight_time_s = 0.0;  // time to landing (0 unless lands)
};

// Free-flight outcome from h0 to h1 at `speed_mps` and `angle_rad`.
FlightOutcome PredictFlight(double speed_mps, double angle_rad, double takeoff_height_m,
                            double landing_height_m, double gravity_mps2 = kStandardGravityMps2);

// Constant-speed angle of greatest distance (closed form above); requires
// v² + 2 g (h0 − h1) > 0, else returns π/2.
double OptimumDistanceAngle(double speed_mps, double takeoff_height_m, double landing_height_m,
                            double gravity_mps2 = kStandardGravityMps2);

// Options of AnalyzeWhatIf().
struct WhatIfOptions {
  double angle_step_rad = 5.0 * 3.14159265358979323846 / 180.0;  // table step from 0 to 90°; > 0
  double speed_loss_mps_per_rad = 1.7;                           // k of the trade-off model; >= 0
  double gravity_mps2 = kStandardGravityMps2;                    // g; > 0
  void Check() const;  // throws InvalidOptions naming the field
};

// The what-if analysis of one take-off.
struct WhatIfAnalysis {
  TakeoffConditions measured;                     // the input
  JumpGoal goal = JumpGoal::kHeight;              // the goal the advice serves
  FlightOutcome measured_outcome;                 // predicted at the measured angle and speed
  std::vector<FlightOutcome> same_speed;          // table angles and the measured one, ascending
  std::vector<FlightOutcome> with_tradeoff;       // same angles, speed from the trade-off model
  double distance_optimum_same_speed_rad = 0.0;   // closed form
  double height_optimum_same_speed_rad = 0.0;     // π/2
  double distance_optimum_tradeoff_rad = 0.0;     // numeric
  double height_optimum_tradeoff_rad = 0.0;       // numeric
  double flight_time_optimum_tradeoff_rad = 0.0;  // numeric
  FlightOutcome best_for_goal;                    // trade-off model at its optimum for `goal`
  std::string advice;                             // one sentence
};

// The what-if analysis for `goal`. Throws InvalidOptions on bad options or
// a negative speed.
WhatIfAnalysis AnalyzeWhatIf(const TakeoffConditions& measured, JumpGoal goal,
                             const WhatIfOptions& options);

}  // namespace takeoff
