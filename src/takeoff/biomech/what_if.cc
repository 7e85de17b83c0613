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

}  // namespace

JumpGoal GoalForSkill(std::string_view skill) {
  if (skill == "standing_long_jump" || skill == "split_leap") return JumpGoal::kDistance;
  if (skill == "back_tuck_salto" || skill == "flic_flac" || skill == "twisting_salto") {
    return JumpGoal::kRotationTime;
  }
  return JumpGoal::kHeight;
}

TakeoffConditions TakeoffConditionsOf(const JumpMetrics& jump) {
  return {jump.takeoff_speed_mps, jump.takeoff_angle_rad, jump.takeoff_com_in_world.z(),
          jump.landing_com_in_world.z()};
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
  for (const double angle : angles) {
    result.same_speed.push_back(same_speed(angle));
    result.with_tradeoff.push_back(with_tradeoff(angle));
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
      break;
    }
  }
  return result;
}

}  // namespace takeoff
