#pragma once

// Synthetic jumps with exact physics for the biomech tests:
// stand → crouch (COM dips) → push → ballistic flight → landing → stand.
// Feet stay planted while in contact and move rigidly with the body in
// flight (optionally split, shortened, rotated); the COM follows smooth
// Hermite curves on the floor and the exact parabola in the air.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "takeoff/motion/body_sample.h"

namespace takeoff::testing {

inline constexpr double kG = 9.81;

// One jump of a synthetic series.
struct SyntheticJumpSpec {
  double stand_before_s = 0.6;   // standing still before the crouch
  double crouch_s = 0.4;         // COM lowering
  double crouch_depth_m = 0.25;  // COM drop
  double push_s = 0.25;          // from the lowest point to take-off
  double extension_m = 0.05;     // COM at take-off above standing height
  Eigen::Vector3d takeoff_velocity_mps = Eigen::Vector3d(0.8, 0.6, 2.8);
  double landing_shortening_m = 0.0;  // legs drawn up by this at touch-down (h1 = h0 - it)
  double somersault_rad = 0.0;        // in flight, + = backward, at a constant rate
  double twist_rad = 0.0;             // in flight, + = to the left, at a constant rate
  double split_rad = 0.0;             // peak angle between the thighs, mid-flight
  double absorb_s = 0.3;              // landing: COM down to its low point
  double absorb_depth_m = 0.2;        // landing low point below standing height
  double recover_s = 0.4;             // back up to standing
};

// Series-wide settings.
struct SyntheticSeriesSpec {
  double fps = 60.0;
  double standing_com_m = 1.0;
  double facing_yaw_rad = 0.3;  // athlete's forward is world x turned by this about z
  Eigen::Vector2d start_xy = Eigen::Vector2d(0.2, 4.0);
  double stand_after_s = 0.6;
  double noise_m = 0.0;  // Gaussian noise on keypoints and COM
  unsigned seed = 1;
  bool provide_orientation = false;  // fill world_from_body (else derived from keypoints)
  std::vector<SyntheticJumpSpec> jumps = {SyntheticJumpSpec{}};
};

// Exact values of one generated jump.
struct SyntheticJumpTruth {
  double takeoff_time_s, landing_time_s, flight_time_s;
  Eigen::Vector3d takeoff_velocity_mps;
  double takeoff_com_height_m, landing_com_height_m;
  double height_m, com_peak_height_m, distance_m;
  int takeoff_frame, landing_frame;
  double base_of_support_m;
  double crouch_start_s, lowest_s, stand_again_s;
};

// A generated series and its truth.
struct SyntheticSeries {
  BodySeries series;
  std::vector<SyntheticJumpTruth> truth;
};

// Keypoints of the standing template relative to the COM, in the body frame
// (x forward, y left, z up); the COM is 1.0 m above the floor.
inline std::array<Eigen::Vector3d, kNumKeypoints> StandingTemplate() {
  std::array<Eigen::Vector3d, kNumKeypoints> k;
  auto set = [&](Keypoint id, double x, double y, double z) {
    k[static_cast<int>(id)] = Eigen::Vector3d(x, y, z - 1.0);
  };
  set(Keypoint::kPelvis, 0.0, 0.0, 0.92);
  set(Keypoint::kLeftHip, 0.0, 0.09, 0.92);
  set(Keypoint::kLeftKnee, 0.03, 0.09, 0.50);
  set(Keypoint::kLeftAnkle, 0.0, 0.10, 0.08);
  set(Keypoint::kLeftToe, 0.15, 0.11, 0.02);
  set(Keypoint::kRightHip, 0.0, -0.09, 0.92);
  set(Keypoint::kRightKnee, 0.03, -0.09, 0.50);
  set(Keypoint::kRightAnkle, 0.0, -0.10, 0.08);
  set(Keypoint::kRightToe, 0.15, -0.11, 0.02);
  set(Keypoint::kNeck, 0.0, 0.0, 1.45);
  set(Keypoint::kHead, 0.02, 0.0, 1.62);
  set(Keypoint::kLeftShoulder, 0.0, 0.18, 1.45);
  set(Keypoint::kLeftElbow, 0.0, 0.20, 1.15);
  set(Keypoint::kLeftWrist, 0.03, 0.20, 0.90);
  set(Keypoint::kRightShoulder, 0.0, -0.18, 1.45);
  set(Keypoint::kRightElbow, 0.0, -0.20, 1.15);
  set(Keypoint::kRightWrist, 0.03, -0.20, 0.90);
  return k;
}

inline bool IsFoot(int k) { return k == 3 || k == 4 || k == 7 || k == 8; }
inline bool IsLeftLeg(int k) { return k == 2 || k == 3 || k == 4; }
inline bool IsRightLeg(int k) { return k == 6 || k == 7 || k == 8; }

// Cubic Hermite from (p0, v0) to (p1, v1) over `duration`, at fraction u.
inline double Hermite(double p0, double v0, double p1, double v1, double duration, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return (2 * u3 - 3 * u2 + 1) * p0 + (u3 - 2 * u2 + u) * duration * v0 + (-2 * u3 + 3 * u2) * p1 +
         (u3 - u2) * duration * v1;
}

inline SyntheticSeries MakeSyntheticSeries(const SyntheticSeriesSpec& spec) {
  const auto tmpl = StandingTemplate();
  const Eigen::Matrix3d world_from_facing =
      Eigen::AngleAxisd(spec.facing_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double h = spec.standing_com_m;

  // Piecewise continuous-time model, evaluated per frame.
  struct Segment {
    SyntheticJumpSpec jump;
    double t_crouch, t_low, t_takeoff, t_land, t_absorbed, t_recovered;
    Eigen::Vector3d com_start;                                  // standing COM before the jump
    Eigen::Vector3d com_takeoff;                                // COM at take-off
    Eigen::Vector3d com_land;                                   // COM at landing
    std::array<Eigen::Vector3d, 4> feet_before, feet_after;     // world foot points
    std::array<Eigen::Vector3d, kNumKeypoints> flight_offsets;  // body frame, from COM
    double push_dx_fraction = 0.5;
  };
  SyntheticSeries out;
  std::vector<Segment> segments;
  double t = 0.0;
  Eigen::Vector3d com(spec.start_xy.x(), spec.start_xy.y(), h);
  const int feet_ids[4] = {3, 4, 7, 8};
  for (const SyntheticJumpSpec& j : spec.jumps) {
    Segment s;
    s.jump = j;
    s.t_crouch = t + j.stand_before_s;
    s.t_low = s.t_crouch + j.crouch_s;
    s.t_takeoff = s.t_low + j.push_s;
    s.com_start = com;
    for (int f = 0; f < 4; ++f) s.feet_before[f] = com + world_from_facing * tmpl[feet_ids[f]];
    const Eigen::Vector3d v = j.takeoff_velocity_mps;
    s.com_takeoff =
        com + Eigen::Vector3d(0.5 * v.x() * j.push_s, 0.5 * v.y() * j.push_s, j.extension_m);
    const double h0 = s.com_takeoff.z();
    const double h1 = h0 - j.landing_shortening_m;
    const double flight = (v.z() + std::sqrt(v.z() * v.z() + 2 * kG * (h0 - h1))) / kG;
    s.t_land = s.t_takeoff + flight;
    s.com_land = s.com_takeoff + Eigen::Vector3d(v.x() * flight, v.y() * flight, h1 - h0);
    s.flight_offsets = tmpl;
    const Eigen::Matrix3d facing_from_world = world_from_facing.transpose();
    for (int f = 0; f < 4; ++f) {
      s.flight_offsets[feet_ids[f]] = facing_from_world * (s.feet_before[f] - s.com_takeoff);
    }
    // Knees between hip and ankle, in the hip's sagittal plane.
    for (const auto& [knee, hip, ankle] :
         {std::array<int, 3>{2, 1, 3}, std::array<int, 3>{6, 5, 7}}) {
      const Eigen::Vector3d mid = 0.5 * (s.flight_offsets[hip] + s.flight_offsets[ankle]);
      s.flight_offsets[knee] = Eigen::Vector3d(mid.x() + 0.03, s.flight_offsets[hip].y(), mid.z());
    }
    for (int f = 0; f < 4; ++f) {
      Eigen::Vector3d o = s.flight_offsets[feet_ids[f]];
      o.z() += j.landing_shortening_m;
      s.feet_after[f] = s.com_land + world_from_facing * o;
    }
    s.t_absorbed = s.t_land + j.absorb_s;
    s.t_recovered = s.t_absorbed + j.recover_s;
    const Eigen::Vector2d vh = v.head<2>();
    com = Eigen::Vector3d(s.com_land.x() + 0.5 * vh.x() * j.absorb_s,
                          s.com_land.y() + 0.5 * vh.y() * j.absorb_s, h);
    t = s.t_recovered;
    segments.push_back(s);

    SyntheticJumpTruth truth;
    truth.takeoff_time_s = s.t_takeoff;
    truth.landing_time_s = s.t_land;
    truth.flight_time_s = flight;
    truth.takeoff_velocity_mps = v;
    truth.takeoff_com_height_m = h0;
    truth.landing_com_height_m = h1;
    truth.height_m = v.z() * v.z() / (2 * kG);
    truth.com_peak_height_m = h0 + truth.height_m;
    truth.distance_m = vh.norm() * flight;
    truth.takeoff_frame = static_cast<int>(std::floor(s.t_takeoff * spec.fps + 1e-9));
    truth.landing_frame = static_cast<int>(std::ceil(s.t_land * spec.fps - 1e-9));
    double extent = 0.0;
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) {
        extent = std::max(extent, (s.feet_before[a] - s.feet_before[b]).head<2>().norm());
      }
    }
    truth.base_of_support_m = extent;
    truth.crouch_start_s = s.t_crouch;
    truth.lowest_s = s.t_low;
    truth.stand_again_s = s.t_recovered;
    out.truth.push_back(truth);
  }
  const double t_end = t + spec.stand_after_s;
  const Eigen::Vector3d final_com = com;

  std::mt19937 rng(spec.seed);
  std::normal_distribution<double> noise(0.0, spec.noise_m);
  BodySeries& series = out.series;
  series.fps = spec.fps;
  const int num_frames = static_cast<int>(std::floor(t_end * spec.fps)) + 1;
  for (int frame = 0; frame < num_frames; ++frame) {
    const double time = frame / spec.fps;
    BodySample sample;
    sample.time_s = time;
    sample.valid = true;
    // Default: standing still at the last standing position.
    Eigen::Vector3d c = final_com;
    std::array<Eigen::Vector3d, 4> feet;
    for (int f = 0; f < 4; ++f) feet[f] = c + world_from_facing * tmpl[feet_ids[f]];
    Eigen::Matrix3d body_rotation = Eigen::Matrix3d::Identity();  // facing frame from body
    bool airborne = false;
    const Segment* current = nullptr;
    double tau = 0.0;
    for (const Segment& s : segments) {
      if (time >= s.t_recovered) continue;
      current = &s;
      const SyntheticJumpSpec& j = s.jump;
      const Eigen::Vector3d v = j.takeoff_velocity_mps;
      feet = s.feet_before;
      c = s.com_start;
      if (time < s.t_crouch) {
      } else if (time < s.t_low) {
        const double u = (time - s.t_crouch) / j.crouch_s;
        c.z() = h - j.crouch_depth_m * 0.5 * (1 - std::cos(std::numbers::pi * u));
      } else if (time < s.t_takeoff) {
        const double u = (time - s.t_low) / j.push_s;
        for (int d = 0; d < 2; ++d) {
          c(d) = Hermite(s.com_start(d), 0.0, s.com_takeoff(d), v(d), j.push_s, u);
        }
        c.z() = Hermite(h - j.crouch_depth_m, 0.0, s.com_takeoff.z(), v.z(), j.push_s, u);
      } else if (time < s.t_land) {
        airborne = true;
        tau = time - s.t_takeoff;
        c = s.com_takeoff + v * tau;
        c.z() -= 0.5 * kG * tau * tau;
        const double u = tau / (s.t_land - s.t_takeoff);
        body_rotation = (Eigen::AngleAxisd(-j.somersault_rad * u, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(j.twist_rad * u, Eigen::Vector3d::UnitZ()))
                            .toRotationMatrix();
      } else {
        feet = s.feet_after;
        const Eigen::Vector3d land_velocity(v.x(), v.y(), v.z() - kG * (s.t_land - s.t_takeoff));
        if (time < s.t_absorbed) {
          const double u = (time - s.t_land) / j.absorb_s;
          const Eigen::Vector3d target(s.com_land.x() + 0.5 * v.x() * j.absorb_s,
                                       s.com_land.y() + 0.5 * v.y() * j.absorb_s,
                                       h - j.absorb_depth_m);
          for (int d = 0; d < 3; ++d) {
            c(d) = Hermite(s.com_land(d), land_velocity(d), target(d), 0.0, j.absorb_s, u);
          }
        } else {
          const double u = (time - s.t_absorbed) / j.recover_s;
          c = Eigen::Vector3d(s.com_land.x() + 0.5 * v.x() * j.absorb_s,
                              s.com_land.y() + 0.5 * v.y() * j.absorb_s,
                              h - j.absorb_depth_m * 0.5 * (1 + std::cos(std::numbers::pi * u)));
        }
      }
      break;
    }
    sample.com_in_world = c;
    if (airborne) {
      const SyntheticJumpSpec& j = current->jump;
      const double flight = current->t_land - current->t_takeoff;
      const double u = tau / flight;
      std::array<Eigen::Vector3d, kNumKeypoints> offsets = current->flight_offsets;
      // Legs drawn up after the first 30% of the flight (smoothstep).
      const double w = std::clamp((u - 0.3) / 0.7, 0.0, 1.0);
      const double shortening = j.landing_shortening_m * w * w * (3 - 2 * w);
      const double half_split = 0.5 * j.split_rad * std::pow(std::sin(std::numbers::pi * u), 2);
      for (int k = 0; k < kNumKeypoints; ++k) {
        if (IsFoot(k)) offsets[k].z() += shortening;
        if (IsLeftLeg(k) || IsRightLeg(k)) {
          const Eigen::Vector3d hip = offsets[IsLeftLeg(k) ? 1 : 5];
          const double a = IsLeftLeg(k) ? -half_split : half_split;
          offsets[k] = hip + Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()) * (offsets[k] - hip);
        }
      }
      for (int k = 0; k < kNumKeypoints; ++k) {
        sample.keypoints_in_world[k] = c + world_from_facing * body_rotation * offsets[k];
      }
    } else {
      for (int k = 0; k < kNumKeypoints; ++k) {
        sample.keypoints_in_world[k] = c + world_from_facing * tmpl[k];
      }
      for (int f = 0; f < 4; ++f) sample.keypoints_in_world[feet_ids[f]] = feet[f];
      for (const auto& [knee, hip, ankle] :
           {std::array<int, 3>{2, 1, 3}, std::array<int, 3>{6, 5, 7}}) {
        const Eigen::Vector3d mid =
            0.5 * (sample.keypoints_in_world[hip] + sample.keypoints_in_world[ankle]);
        sample.keypoints_in_world[knee] = mid + world_from_facing * Eigen::Vector3d(0.03, 0.0, 0.0);
      }
    }
    const Eigen::Matrix3d world_from_body = world_from_facing * body_rotation;
    sample.principal_axis = world_from_body.col(2);
    if (spec.provide_orientation) sample.world_from_body = Eigen::Quaterniond(world_from_body);
    if (spec.noise_m > 0.0) {
      for (Eigen::Vector3d& k : sample.keypoints_in_world) {
        k += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      }
      sample.com_in_world += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    }
    series.samples.push_back(sample);
  }
  return out;
}

// Marks `frame` of `series` lost, filling its data with NaN.
inline void LoseFrame(BodySeries* series, int frame) {
  BodySample& s = series->samples[frame];
  s.valid = false;
  const double nan = std::nan("");
  for (Eigen::Vector3d& k : s.keypoints_in_world) k.setConstant(nan);
  s.com_in_world.setConstant(nan);
  s.principal_axis.setConstant(nan);
  s.world_from_body.reset();
}

}  // namespace takeoff::testing
