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

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "takeoff/biomech/ballistic.h"
#include "takeoff/biomech/body_inertia.h"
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
  // Rotation (flight_dynamics.h); `rotation_known` false leaves every
  // somersault at 0. The somersault of a flight of time T in the shape shown
  // is L_s · mean(1/I_s) · T; in a standard shape L_s / I_shape · T.
  bool rotation_known = false;
  double somersault_angular_momentum = 0.0;  // L_s, kg m²/s, + = backward
  double mean_inverse_inertia = 0.0;         // time mean of 1 / I_s(t) in flight, 1 / (kg m²)
  std::array<double, kNumFlightShapes> shape_inertia{};  // I_s of tuck, pike, layout, kg m²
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
  double somersault_rad = 0.0;  // in the shape shown, over flight_time_s (+ = backward)
};

// What it takes to reach the next half turn beyond the predicted somersault
// (in its direction), each change alone, the rest as measured.
struct NextHalfTurn {
  bool valid = false;                   // a rotation was known and not ~0
  double target_rad = 0.0;              // the next multiple of π beyond |predicted|, signed
  double flight_time_s = 0.0;           // flight time that reaches it (shape, L kept)
  std::optional<double> angle_rad;      // take-off angle giving that time at the measured speed
  std::optional<double> speed_mps;      // take-off speed giving it at the measured angle
  double angular_momentum = 0.0;        // L_s reaching it in the measured flight time and shape
  double angular_momentum_gain = 0.0;   // that / measured − 1
  std::optional<FlightShape> shape;     // most open standard shape reaching it (L, time kept)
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
  // Somersault of the measured flight time in each standard shape (rad, + =
  // backward; 0 without rotation), indexed by FlightShape.
  std::array<double, kNumFlightShapes> shape_somersault_rad{};
  double predicted_somersault_rad = 0.0;  // in the shape shown, measured take-off
  NextHalfTurn next_half_turn;
  std::string advice;                             // one sentence (rotation goal: with the turn)
};

// The what-if analysis for `goal`. Throws InvalidOptions on bad options or
// a negative speed.
WhatIfAnalysis AnalyzeWhatIf(const TakeoffConditions& measured, JumpGoal goal,
                             const WhatIfOptions& options);

}  // namespace takeoff
