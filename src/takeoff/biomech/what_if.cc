#include "takeoff/biomech/what_if.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numbers>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Score of an outcome for a goal; -inf when it does not land.
double Score(const FlightOutcome& outcome, JumpGoal goal) {
  switch (goal) {
    case JumpGoal::kHeight:
      return outcome.height_m;
    case JumpGoal::kDistance:
      return outcome.lands ? outcome.distance_m : -std::numeric_limits<double>::infinity();
    case JumpGoal::kRotationTime:
      return outcome.lands ? outcome.flight_time_s : -std::numeric_limits<double>::infinity();
  }
  return 0.0;
}

// Angle in [0, π/2] maximising score(angle): a 0.5° scan, then golden-section
// search in the bracket around the best scan point (the scores are unimodal
// over that bracket).
double Maximise(const std::function<double(double)>& score) {
  constexpr int kSteps = 180;
  int best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSteps; ++i) {
    const double s = score(kHalfPi * i / kSteps);
    if (s > best_score) {
      best_score = s;
      best = i;
    }
  }
  double lo = kHalfPi * std::max(best - 1, 0) / kSteps;
  double hi = kHalfPi * std::min(best + 1, kSteps) / kSteps;
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
  double s1 = score(x1), s2 = score(x2);
  for (int iteration = 0; iteration < 60; ++iteration) {
    if (s1 < s2) {
      lo = x1;
      x1 = x2;
      s1 = s2;
      x2 = lo + ratio * (hi - lo);
      s2 = score(x2);
    } else {
      hi = x2;
      x2 = x1;
      s2 = s1;
      x1 = hi - ratio * (hi - lo);
      s1 = score(x1);
    }
  }
  const double refined = 0.5 * (lo + hi);
  return score(refined) >= best_score ? refined : kHalfPi * best / kSteps;
}

std::string Format(const char* format, double a, double b, double c) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), format, a, b, c);
  return buffer;
}

// Turns the sentence in `advice` (ending in a full stop) into one that also
// says what the take-off's angular momentum gives and what the next half
// turn needs.
void AddRotationAdvice(const WhatIfAnalysis& analysis, std::string* advice) {
  const NextHalfTurn& next = analysis.next_half_turn;
  if (!next.valid || advice->empty()) return;
  advice->pop_back();  // the full stop
  const double turned_deg = std::abs(analysis.predicted_somersault_rad) * kDegPerRad;
  const double tuck_deg =
      std::abs(analysis.shape_somersault_rad[static_cast<int>(FlightShape::kTuck)]) * kDegPerRad;
  char buffer[512];
  std::snprintf(buffer, sizeof(buffer),
                "; your take-off's angular momentum turns you %.0f° in the shape you showed "
                "(%.0f° tucked), and %.0f° needs %.0f %% more of it",
                turned_deg, tuck_deg, std::abs(next.target_rad) * kDegPerRad,
                100.0 * next.angular_momentum_gain);
  *advice += buffer;
  if (next.shape && *next.shape != FlightShape::kTuck) {
    *advice += std::string(", or the same take-off in a ") + FlightShapeName(*next.shape);
  } else if (next.shape) {
    *advice += ", or the same take-off in a tight tuck";
  }
  if (next.angle_rad) {
    std::snprintf(buffer, sizeof(buffer), ", or %.2f s in the air (a %.0f° take-off at this speed)",
                  next.flight_time_s, *next.angle_rad * kDegPerRad);
    *advice += buffer;
  } else if (next.speed_mps) {
    std::snprintf(buffer, sizeof(buffer), ", or %.2f s in the air (%.1f m/s at this angle)",
                  next.flight_time_s, *next.speed_mps);
    *advice += buffer;
  }
  *advice += ".";
}

}  // namespace

JumpGoal GoalForSkill(std::string_view skill) {
  if (skill == "standing_long_jump" || skill == "split_leap") return JumpGoal::kDistance;
  if (skill == "back_tuck_salto" || skill == "flic_flac" || skill == "twisting_salto") {
    return JumpGoal::kRotationTime;
  }
  return JumpGoal::kHeight;
}

TakeoffConditions TakeoffConditionsOf(const JumpMetrics& jump) {
  TakeoffConditions c;
  c.speed_mps = jump.takeoff_speed_mps;
  c.angle_rad = jump.takeoff_angle_rad;
  c.takeoff_height_m = jump.takeoff_com_in_world.z();
  c.landing_height_m = jump.landing_com_in_world.z();
  const FlightDynamics& d = jump.dynamics;
  // A flight with hand supports is several arcs with several angular
  // momenta: no single take-off predicts its turn.
  if (d.valid && d.mean_inverse_inertia > 0.0 && jump.hand_supports.empty()) {
    c.rotation_known = true;
    c.somersault_angular_momentum = d.somersault_angular_momentum;
    c.mean_inverse_inertia = d.mean_inverse_inertia;
    c.shape_inertia = d.shape_inertia;
  }
  return c;
}

FlightOutcome PredictFlight(double speed_mps, double angle_rad, double takeoff_height_m,
                            double landing_height_m, double gravity_mps2) {
  FlightOutcome outcome;
  outcome.angle_rad = angle_rad;
  outcome.speed_mps = speed_mps;
  const double vz = speed_mps * std::sin(angle_rad);
  const double vh = speed_mps * std::cos(angle_rad);
  outcome.height_m = vz > 0.0 ? vz * vz / (2.0 * gravity_mps2) : 0.0;
  const double discriminant = vz * vz + 2.0 * gravity_mps2 * (takeoff_height_m - landing_height_m);
  if (discriminant < 0.0) return outcome;
  const double time = (vz + std::sqrt(discriminant)) / gravity_mps2;
  if (time <= 0.0) return outcome;
  outcome.lands = true;
  outcome.flight_time_s = time;
  outcome.distance_m = vh * time;
  return outcome;
}

double OptimumDistanceAngle(double speed_mps, double takeoff_height_m, double landing_height_m,
                            double gravity_mps2) {
  const double q =
      speed_mps * speed_mps + 2.0 * gravity_mps2 * (takeoff_height_m - landing_height_m);
  if (q <= 0.0) return kHalfPi;
  return std::atan2(speed_mps, std::sqrt(q));
}

void WhatIfOptions::Check() const {
  CheckOption(angle_step_rad > 0.0, "angle_step_rad", angle_step_rad, "angle_step_rad > 0");
  CheckOption(speed_loss_mps_per_rad >= 0.0, "speed_loss_mps_per_rad", speed_loss_mps_per_rad,
              "speed_loss_mps_per_rad >= 0");
  CheckOption(gravity_mps2 > 0.0, "gravity_mps2", gravity_mps2, "gravity_mps2 > 0");
}

WhatIfAnalysis AnalyzeWhatIf(const TakeoffConditions& measured, JumpGoal goal,
                             const WhatIfOptions& options) {
  options.Check();
  CheckOption(measured.speed_mps >= 0.0, "speed_mps", measured.speed_mps, "speed_mps >= 0");
  const double g = options.gravity_mps2;
  const double h0 = measured.takeoff_height_m;
  const double h1 = measured.landing_height_m;
  const double k = options.speed_loss_mps_per_rad;
  const double v0 = measured.speed_mps + k * measured.angle_rad;
  auto tradeoff_speed = [&](double angle) { return std::max(0.0, v0 - k * angle); };
  auto same_speed = [&](double angle) {
    return PredictFlight(measured.speed_mps, angle, h0, h1, g);
  };
  auto with_tradeoff = [&](double angle) {
    return PredictFlight(tradeoff_speed(angle), angle, h0, h1, g);
  };

  WhatIfAnalysis result;
  result.measured = measured;
  result.goal = goal;
  result.measured_outcome = same_speed(measured.angle_rad);
  std::vector<double> angles;
  for (int i = 0;; ++i) {
    const double angle = i * options.angle_step_rad;
    if (angle > kHalfPi + 1e-12) break;
    angles.push_back(std::min(angle, kHalfPi));
  }
  angles.push_back(measured.angle_rad);
  std::sort(angles.begin(), angles.end());
  angles.erase(std::unique(angles.begin(), angles.end(),
                           [](double a, double b) { return std::abs(a - b) < 1e-9; }),
               angles.end());
  // Somersault rate in the shape shown (0 without rotation).
  const double rate = measured.rotation_known
                          ? measured.somersault_angular_momentum * measured.mean_inverse_inertia
                          : 0.0;
  auto with_turn = [rate](FlightOutcome outcome) {
    outcome.somersault_rad = rate * outcome.flight_time_s;
    return outcome;
  };
  result.measured_outcome = with_turn(result.measured_outcome);
  for (const double angle : angles) {
    result.same_speed.push_back(with_turn(same_speed(angle)));
    result.with_tradeoff.push_back(with_turn(with_tradeoff(angle)));
  }
  result.predicted_somersault_rad = result.measured_outcome.somersault_rad;
  const double measured_time = result.measured_outcome.flight_time_s;
  if (measured.rotation_known) {
    for (int k = 0; k < kNumFlightShapes; ++k) {
      const double inertia = measured.shape_inertia[k];
      result.shape_somersault_rad[k] =
          inertia > 0.0 ? measured.somersault_angular_momentum / inertia * measured_time : 0.0;
    }
  }
  // The next half turn, each change alone.
  constexpr double kMinTurnRad = 1.0 * std::numbers::pi / 180.0;
  NextHalfTurn& next = result.next_half_turn;
  if (measured.rotation_known && std::abs(result.predicted_somersault_rad) >= kMinTurnRad &&
      measured_time > 0.0) {
    const double turned = std::abs(result.predicted_somersault_rad);
    const double sign = result.predicted_somersault_rad > 0.0 ? 1.0 : -1.0;
    next.valid = true;
    next.target_rad = sign * std::numbers::pi * (std::floor(turned / std::numbers::pi + 1e-9) + 1.0);
    const double factor = std::abs(next.target_rad) / turned;
    next.flight_time_s = measured_time * factor;
    next.angular_momentum = measured.somersault_angular_momentum * factor;
    next.angular_momentum_gain = factor - 1.0;
    // Angle at the measured speed: T(θ) rises with θ.
    if (same_speed(kHalfPi).flight_time_s >= next.flight_time_s) {
      double lo = -kHalfPi, hi = kHalfPi;
      for (int i = 0; i < 80; ++i) {
        const double mid = 0.5 * (lo + hi);
        (same_speed(mid).flight_time_s >= next.flight_time_s ? hi : lo) = mid;
      }
      next.angle_rad = hi;
    }
    // Speed at the measured angle: h0 + v_z T − g T²/2 = h1.
    const double t = next.flight_time_s;
    const double vz = (h1 - h0 + 0.5 * g * t * t) / t;
    if (std::sin(measured.angle_rad) > 0.01 && vz > 0.0) {
      next.speed_mps = vz / std::sin(measured.angle_rad);
    }
    // The most open standard shape that reaches it (layout, pike, tuck).
    for (const FlightShape shape : {FlightShape::kLayout, FlightShape::kPike, FlightShape::kTuck}) {
      if (std::abs(result.shape_somersault_rad[static_cast<int>(shape)]) >=
          std::abs(next.target_rad)) {
        next.shape = shape;
        break;
      }
    }
  }
  result.distance_optimum_same_speed_rad = OptimumDistanceAngle(measured.speed_mps, h0, h1, g);
  result.height_optimum_same_speed_rad = kHalfPi;
  result.distance_optimum_tradeoff_rad =
      Maximise([&](double a) { return Score(with_tradeoff(a), JumpGoal::kDistance); });
  result.height_optimum_tradeoff_rad =
      Maximise([&](double a) { return Score(with_tradeoff(a), JumpGoal::kHeight); });
  result.flight_time_optimum_tradeoff_rad =
      Maximise([&](double a) { return Score(with_tradeoff(a), JumpGoal::kRotationTime); });
  const double best_angle = goal == JumpGoal::kHeight     ? result.height_optimum_tradeoff_rad
                            : goal == JumpGoal::kDistance ? result.distance_optimum_tradeoff_rad
                                                          : result.flight_time_optimum_tradeoff_rad;
  result.best_for_goal = with_tradeoff(best_angle);

  // Advice: the gain the trade-off model predicts at its optimum.
  const FlightOutcome& now = result.measured_outcome;
  const FlightOutcome& best = result.best_for_goal;
  const double best_deg = best_angle * kDegPerRad;
  const double now_deg = measured.angle_rad * kDegPerRad;
  switch (goal) {
    case JumpGoal::kHeight: {
      const double gain_cm = 100.0 * (best.height_m - now.height_m);
      result.advice =
          gain_cm < 1.0
              ? Format(
                    "Your take-off angle of %.0f° is already the best for height: no other "
                    "angle gains 1 cm at the speed you can reach there.",
                    now_deg, 0.0, 0.0)
              : Format(
                    "At %.0f° with the speed you could keep there (%.1f m/s) you would have "
                    "gone %.0f cm higher.",
                    best_deg, best.speed_mps, gain_cm);
      break;
    }
    case JumpGoal::kDistance: {
      const double gain_cm = 100.0 * (best.distance_m - now.distance_m);
      result.advice =
          gain_cm < 1.0
              ? Format(
                    "Your take-off angle of %.0f° is already the best for distance: no "
                    "other angle gains 1 cm at the speed you can reach there.",
                    now_deg, 0.0, 0.0)
              : Format(
                    "At %.0f° with the speed you could keep there (%.1f m/s) you would have "
                    "gone %.0f cm further.",
                    best_deg, best.speed_mps, gain_cm);
      break;
    }
    case JumpGoal::kRotationTime: {
      const double gain_s = best.flight_time_s - now.flight_time_s;
      result.advice =
          gain_s < 0.01
              ? Format(
                    "Your take-off angle of %.0f° is already the best for time to rotate: no "
                    "other angle gains 0.01 s in the air at the speed you can reach there.",
                    now_deg, 0.0, 0.0)
              : Format(
                    "At %.0f° with the speed you could keep there (%.1f m/s) you would have "
                    "had %.2f s more in the air to rotate.",
                    best_deg, best.speed_mps, gain_s);
      AddRotationAdvice(result, &result.advice);
      break;
    }
  }
  return result;
}

}  // namespace takeoff
