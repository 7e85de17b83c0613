#pragma once

// Authored motion with exact physics for every skill of docs/formats.md.
//
// Each clip is stand -> (approach) -> crouch -> push -> flight -> landing ->
// stand. On the floor the feet are planted: the root is placed so that the
// lowest sole point touches z = 0 and the supporting foot does not slide.
// In flight the whole-body centre of mass (from the segment masses of
// MassModel) follows the ballistic parabola with g = 9.81 m/s^2 exactly:
// the root is placed at com(t) - com_offset(pose(t)), so the body rotates
// about its centre of mass. Landing is the instant the lowest sole point
// (or, for a flic-flac, the hands) reaches the floor, found by bisection.
//
// The push is kinematic (feet planted), so the COM velocity jumps to the
// flight's take-off velocity at the take-off instant; the truth's take-off
// velocity is the flight's, exactly.
//
// To add a skill: add its key poses and rotation in SkillPlan() in
// skill_motion.cc and its parameter ranges in SampleSkillParameters().

#include <array>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "takeoff/body/kinematics.h"
#include "takeoff/body/mass_model.h"
#include "takeoff/body/skeleton.h"
#include "takeoff/io/names.h"

namespace takeoff::synth {

inline constexpr double kGravity = 9.81;  // m/s^2, formats.md

// What varies from one authored jump to the next (drawn from the seed).
struct SkillParameters {
  io::Skill skill = io::Skill::kStraightJump;
  double takeoff_speed = 3.0;       // m/s, speed of the COM at take-off
  double takeoff_angle = 1.4;       // radians above the horizontal
  double somersault = 0.0;          // radians over the flight, + = backward
  double twist = 0.0;               // radians over the flight, + = to the athlete's left
  double split = 0.0;               // radians between the thighs at the flight's peak (split, straddle)
  double crouch_depth = 1.2;        // knee flexion at the bottom of the crouch, radians
  double arm_swing = 1.0;           // 0..1, how far the arms swing
  double facing = 0.0;              // yaw of the athlete about world z, radians (0 faces +y)
  double stand_time = 0.5;          // seconds before the countermovement starts
  double run_up_speed = 0.0;        // m/s, only for skills with a run-up
  Eigen::Vector2d start_xy = Eigen::Vector2d::Zero();  // where the athlete stands (world, metres)
};

// Heel and toe of a sole in the foot's own frame: the sole lies ankle height
// below the ankle joint centre (body/skeleton.h). Shared by authored and
// captured motion for floor contact.
std::array<Eigen::Vector3d, 2> SolePointsInFoot(const Skeleton& skeleton);

// Draws parameters for `skill` within ranges that real athletes show.
SkillParameters SampleSkillParameters(io::Skill skill, std::mt19937* rng);

// Exact event times and take-off state of an authored jump.
struct JumpEvents {
  double takeoff_time = 0;   // s, feet leave the floor
  double landing_time = 0;   // s, first floor contact after the flight
  double start_time = 0;     // s, start of the countermovement (or run-up)
  double end_time = 0;       // s, back to standing
  double hands_down_time = -1;  // s, flic-flac only: hands reach the floor
  double hands_up_time = -1;    // s, flic-flac only: hands leave the floor
  Eigen::Vector3d takeoff_com = Eigen::Vector3d::Zero();       // world, m
  Eigen::Vector3d takeoff_velocity = Eigen::Vector3d::Zero();  // world, m/s
};

// A whole authored clip: the pose at any time, with phase and events.
class SkillMotion {
 public:
  // Builds the motion; `skeleton` and `masses` are copied.
  SkillMotion(const SkillParameters& parameters, const Skeleton& skeleton,
              const MassModel& masses);

  // Duration of the clip, seconds.
  double duration() const { return duration_; }
  // The exact events.
  const JumpEvents& events() const { return events_; }
  const SkillParameters& parameters() const { return parameters_; }

  // The pose at time t (any t in [0, duration]).
  Pose PoseAt(double t) const;
  // The phase at time t.
  io::Phase PhaseAt(double t) const;
  // The whole-body COM at time t (world).
  Eigen::Vector3d ComAt(double t) const;
  // Somersault (+ backward) and twist (+ to the left) of the body at time t,
  // radians, as authored (the root's rotation relative to its facing).
  Eigen::Vector2d RotationAt(double t) const;

 private:
  // Joint angles and body orientation (root at the origin) at time t.
  Pose ShapeAt(double t) const;
  // Lowest sole point of a pose, world z, and the foot's horizontal position.
  double LowestSoleHeight(const Pose& pose) const;
  Eigen::Vector2d SupportPointXy(const Pose& pose) const;
  // The COM of `pose` relative to its root position.
  Eigen::Vector3d ComOffset(const Pose& pose) const;
  // Places the root so the lowest sole point is on the floor and the support
  // point is at `support_xy`.
  Pose Planted(Pose pose, const Eigen::Vector2d& support_xy) const;
  // The pose during flight (COM on the parabola).
  Pose InFlight(double t) const;
  double LowestHandHeight(const Pose& pose) const;
  // Places the root so the fingertips are on the floor around `hands_xy`.
  Pose PlantedOnHands(Pose pose, const Eigen::Vector2d& hands_xy) const;
  Eigen::Vector2d HandsXy(const Pose& pose) const;
  // First instant in (from, from + limit) when height(InFlight(t)) <= 0.
  template <typename Height>
  double FirstTouch(double from, double limit, Height&& height) const;
  // Flic-flac: the second flight (hands to feet) has begun at t.
  bool InSecondFlight(double t) const { return hand_support_ && t >= events_.hands_up_time; }
  bool OnHands(double t) const {
    return hand_support_ && t >= events_.hands_down_time && t < events_.hands_up_time;
  }

  SkillParameters parameters_;
  Skeleton skeleton_;
  MassModel masses_;
  JumpEvents events_;
  double duration_ = 0;
  // Key times of the timeline.
  double crouch_start_ = 0, crouch_bottom_ = 0, landed_absorb_ = 0;
  double nominal_flight_ = 0;
  Eigen::Vector2d takeoff_support_xy_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d landing_support_xy_ = Eigen::Vector2d::Zero();
  double approach_time_ = 0;
  // Flic-flac hand support (the first flight ends on the hands).
  bool hand_support_ = false;
  double first_flight_nominal_ = 0;   // take-off to hands down, nominal
  double second_flight_nominal_ = 0;  // hands up to feet down, nominal
  double somersault_rate_ = 0;        // rad/s in the first flight and on the hands
  double rotation_hands_up_ = 0;      // somersault when the hands leave the floor
  Eigen::Vector2d hands_xy_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d second_com_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d second_velocity_ = Eigen::Vector3d::Zero();
};

}  // namespace takeoff::synth
