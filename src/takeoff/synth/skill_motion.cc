#include "takeoff/synth/skill_motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

namespace takeoff::synth {
namespace {

using io::Phase;
using io::Skill;

double Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

double Uniform(std::mt19937* rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(*rng);
}

// Joint angles built by name, in degrees; everything else zero.
class KeyPose {
 public:
  KeyPose& Set(Dof dof, double degrees) {
    angles_[static_cast<int>(dof)] = DegToRad(degrees);
    return *this;
  }
  // Both sides of a mirrored pair.
  KeyPose& Both(Dof left, Dof right, double degrees) { return Set(left, degrees).Set(right, degrees); }
  const JointVector& angles() const { return angles_; }

 private:
  JointVector angles_ = JointVector::Zero();
};

KeyPose Standing() {
  KeyPose p;
  p.Both(Dof::kLeftElbowFlexion, Dof::kRightElbowFlexion, 12)
      .Both(Dof::kLeftShoulderAbduction, Dof::kRightShoulderAbduction, 6)
      .Both(Dof::kLeftKneeFlexion, Dof::kRightKneeFlexion, 3)
      .Both(Dof::kLeftHipAbduction, Dof::kRightHipAbduction, 3);
  return p;
}

KeyPose Crouch(double knee_deg, double arm_swing) {
  KeyPose p;
  p.Both(Dof::kLeftKneeFlexion, Dof::kRightKneeFlexion, knee_deg)
      .Both(Dof::kLeftHipFlexion, Dof::kRightHipFlexion, knee_deg * 0.95)
      .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, knee_deg * 0.42)
      .Set(Dof::kLumbarFlexion, knee_deg * 0.25)
      .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, -50 * arm_swing)
      .Both(Dof::kLeftElbowFlexion, Dof::kRightElbowFlexion, 15)
      .Both(Dof::kLeftHipAbduction, Dof::kRightHipAbduction, 3);
  return p;
}

KeyPose Takeoff(double arm_swing) {
  KeyPose p;
  p.Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -35)
      .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 60 + 100 * arm_swing)
      .Both(Dof::kLeftElbowFlexion, Dof::kRightElbowFlexion, 8)
      .Both(Dof::kLeftKneeFlexion, Dof::kRightKneeFlexion, 2)
      .Set(Dof::kNeckFlexion, -5);
  return p;
}

KeyPose Landing() {
  KeyPose p;
  p.Both(Dof::kLeftKneeFlexion, Dof::kRightKneeFlexion, 15)
      .Both(Dof::kLeftHipFlexion, Dof::kRightHipFlexion, 15)
      .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -15)
      .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 90)
      .Both(Dof::kLeftElbowFlexion, Dof::kRightElbowFlexion, 10);
  return p;
}

KeyPose Absorb() {
  KeyPose p = Crouch(65, 0.0);
  p.Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 70);
  return p;
}

// The shape held at the peak of the flight.
KeyPose FlightShape(const SkillParameters& s) {
  const double split_deg = RadToDeg(s.split);
  KeyPose p;
  switch (s.skill) {
    case Skill::kTuckJump:
    case Skill::kBackTuckSalto:
      p.Both(Dof::kLeftHipFlexion, Dof::kRightHipFlexion, 125)
          .Both(Dof::kLeftKneeFlexion, Dof::kRightKneeFlexion, 130)
          .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 45)
          .Both(Dof::kLeftElbowFlexion, Dof::kRightElbowFlexion, 80)
          .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -30)
          .Set(Dof::kLumbarFlexion, 25);
      break;
    case Skill::kPikeJump:
      p.Both(Dof::kLeftHipFlexion, Dof::kRightHipFlexion, 115)
          .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 95)
          .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -40)
          .Set(Dof::kLumbarFlexion, 20);
      break;
    case Skill::kStraddleJump:
      p.Both(Dof::kLeftHipFlexion, Dof::kRightHipFlexion, 85)
          .Both(Dof::kLeftHipAbduction, Dof::kRightHipAbduction, std::min(85.0, split_deg / 2))
          .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 90)
          .Both(Dof::kLeftShoulderAbduction, Dof::kRightShoulderAbduction, 35)
          .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -40)
          .Set(Dof::kLumbarFlexion, 15);
      break;
    case Skill::kSplitLeap: {
      const double back = std::min(40.0, split_deg * 0.28);
      p.Set(Dof::kLeftHipFlexion, std::min(145.0, split_deg - back))
          .Set(Dof::kRightHipFlexion, -back)
          .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -40)
          .Set(Dof::kLeftShoulderAbduction, 100)
          .Set(Dof::kRightShoulderAbduction, 100)
          .Set(Dof::kLumbarFlexion, -10);
      break;
    }
    case Skill::kStandingLongJump:
      p.Both(Dof::kLeftHipFlexion, Dof::kRightHipFlexion, 70)
          .Both(Dof::kLeftKneeFlexion, Dof::kRightKneeFlexion, 60)
          .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 100)
          .Set(Dof::kLumbarFlexion, 15);
      break;
    case Skill::kTwistingSalto:
      p.Both(Dof::kLeftShoulderAbduction, Dof::kRightShoulderAbduction, 15)
          .Both(Dof::kLeftElbowFlexion, Dof::kRightElbowFlexion, 120)
          .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 20)
          .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -40);
      break;
    case Skill::kFlicFlac:
      p.Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 170)
          .Set(Dof::kLumbarFlexion, -25)
          .Both(Dof::kLeftHipFlexion, Dof::kRightHipFlexion, -15)
          .Set(Dof::kNeckFlexion, -35)
          .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -35);
      break;
    default:  // straight jump
      p.Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 165)
          .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -40);
      break;
  }
  return p;
}

JointVector Blend(const JointVector& a, const JointVector& b, double w) { return a + (b - a) * w; }

bool HasRunUp(Skill skill) { return skill == Skill::kSplitLeap; }


}  // namespace

std::array<Eigen::Vector3d, 2> SolePointsInFoot(const Skeleton& skeleton) {
  const double length = skeleton.dimension(Dimension::kFootLength);
  const double ankle = skeleton.dimension(Dimension::kAnkleHeight);
  return {Eigen::Vector3d(0.0, -kHeelFractionOfFoot * length, -ankle),
          Eigen::Vector3d(0.0, (1.0 - kHeelFractionOfFoot) * length, -ankle)};
}

SkillParameters SampleSkillParameters(Skill skill, std::mt19937* rng) {
  SkillParameters s;
  s.skill = skill;
  s.crouch_depth = DegToRad(Uniform(rng, 60, 95));
  s.arm_swing = Uniform(rng, 0.5, 1.0);
  s.stand_time = Uniform(rng, 0.35, 0.6);
  s.facing = DegToRad(Uniform(rng, -8, 8));
  const double vertical_angle = DegToRad(Uniform(rng, 80, 88));
  switch (skill) {
    case Skill::kStraightJump:
    case Skill::kTuckJump:
    case Skill::kPikeJump:
    case Skill::kStraddleJump:
      s.takeoff_speed = Uniform(rng, 2.4, 3.1);
      s.takeoff_angle = vertical_angle;
      s.split = skill == Skill::kStraddleJump ? DegToRad(Uniform(rng, 100, 160)) : 0.0;
      break;
    case Skill::kSplitLeap:
      s.takeoff_speed = Uniform(rng, 3.2, 4.2);
      s.takeoff_angle = DegToRad(Uniform(rng, 38, 52));
      s.split = DegToRad(Uniform(rng, 140, 180));
      s.run_up_speed = Uniform(rng, 2.2, 3.0);
      s.crouch_depth = DegToRad(Uniform(rng, 30, 45));
      break;
    case Skill::kStandingLongJump:
      s.takeoff_speed = Uniform(rng, 2.8, 3.5);
      s.takeoff_angle = DegToRad(Uniform(rng, 30, 45));
      break;
    case Skill::kBackTuckSalto:
      s.takeoff_speed = Uniform(rng, 3.3, 3.9);
      s.takeoff_angle = DegToRad(Uniform(rng, 95, 102));  // slightly backward
      s.somersault = DegToRad(360);
      break;
    case Skill::kTwistingSalto:
      s.takeoff_speed = Uniform(rng, 3.6, 4.2);
      s.takeoff_angle = DegToRad(Uniform(rng, 93, 100));
      s.somersault = DegToRad(360);
      s.twist = DegToRad(std::uniform_int_distribution<int>(0, 1)(*rng) ? 360 : -360);
      break;
    case Skill::kFlicFlac:
      s.takeoff_speed = Uniform(rng, 3.0, 3.6);
      s.takeoff_speed = Uniform(rng, 3.3, 3.8);
      s.takeoff_angle = DegToRad(Uniform(rng, 118, 128));  // backward
      s.somersault = DegToRad(360);
      s.crouch_depth = DegToRad(Uniform(rng, 50, 70));
      break;
    case Skill::kUnknown:
      throw UsageError("synth: cannot author the skill 'unknown'");
  }
  return s;
}

SkillMotion::SkillMotion(const SkillParameters& parameters, const Skeleton& skeleton,
                         const MassModel& masses)
    : parameters_(parameters), skeleton_(skeleton), masses_(masses) {
  const SkillParameters& s = parameters_;
  CheckOption(s.takeoff_speed > 0.5 && s.takeoff_speed < 10, "takeoff_speed", s.takeoff_speed,
              "0.5 < takeoff_speed < 10");
  CheckOption(std::sin(s.takeoff_angle) > 0.2, "takeoff_angle", s.takeoff_angle,
              "sin(takeoff_angle) > 0.2");
  // Timeline on the floor.
  approach_time_ = HasRunUp(s.skill) ? 1.05 : 0.0;
  crouch_start_ = s.stand_time + approach_time_;
  const double crouch_duration = HasRunUp(s.skill) ? 0.12 : 0.42;
  const double push_duration = HasRunUp(s.skill) ? 0.12 : 0.24;
  crouch_bottom_ = crouch_start_ + crouch_duration;
  events_.start_time = s.stand_time;
  events_.takeoff_time = crouch_bottom_ + push_duration;
  takeoff_support_xy_ = s.start_xy + Eigen::Vector2d(-std::sin(s.facing), std::cos(s.facing)) *
                                         (s.run_up_speed * approach_time_);

  // Take-off state: the take-off pose planted on the floor.
  const Pose takeoff_pose = Planted(ShapeAt(events_.takeoff_time - 1e-9), takeoff_support_xy_);
  events_.takeoff_com = takeoff_pose.root_position + ComOffset(takeoff_pose);
  const Eigen::Vector3d forward(-std::sin(s.facing), std::cos(s.facing), 0.0);
  events_.takeoff_velocity = s.takeoff_speed * (std::cos(s.takeoff_angle) * forward +
                                                std::sin(s.takeoff_angle) * Eigen::Vector3d::UnitZ());
  nominal_flight_ = 2.0 * events_.takeoff_velocity.z() / kGravity;
  const double kNotYet = 1e9;
  events_.landing_time = kNotYet;
  double landing_search_from = events_.takeoff_time + 0.5 * nominal_flight_;
  if (s.skill == Skill::kFlicFlac) {
    // Handstand height: the flight shape turned upside down on its fingertips.
    hand_support_ = true;
    Pose inverted = ShapeAt(events_.takeoff_time - 1e-9);
    inverted.joint_angles = FlightShape(s).angles();
    const Eigen::Quaterniond upside_down =
        Eigen::AngleAxisd(s.facing, Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
    const Eigen::AngleAxisd aa(upside_down);
    inverted.root_rotation = aa.axis() * aa.angle();
    const double handstand_com = ComOffset(inverted).z() - LowestHandHeight(inverted);
    const double vz = events_.takeoff_velocity.z();
    const double disc = vz * vz + 2 * kGravity * (events_.takeoff_com.z() - handstand_com);
    if (disc < 0) throw LogicError("synth: flic-flac take-off too weak to reach the hands");
    first_flight_nominal_ = (vz + std::sqrt(disc)) / kGravity;
    somersault_rate_ = DegToRad(180) / first_flight_nominal_;
    events_.hands_down_time = events_.hands_up_time = kNotYet;
    events_.hands_down_time = FirstTouch(events_.takeoff_time + 0.05, 2.0, [&](double t) {
      const Pose pose = InFlight(t);
      if (LowestSoleHeight(pose) <= 0) throw LogicError("synth: flic-flac feet touch before the hands");
      return LowestHandHeight(pose);
    });
    hands_xy_ = HandsXy(InFlight(events_.hands_down_time));
    events_.hands_up_time = events_.hands_down_time + 0.14;
    rotation_hands_up_ = somersault_rate_ * (events_.hands_up_time - events_.takeoff_time);
    // Second flight: from the hands, backwards and up.
    const Eigen::Vector3d forward(-std::sin(s.facing), std::cos(s.facing), 0.0);
    second_velocity_ = -1.3 * forward + Eigen::Vector3d(0, 0, 1.6);
    second_flight_nominal_ = 2.0 * second_velocity_.z() / kGravity;
    const Pose off_hands = PlantedOnHands(ShapeAt(events_.hands_up_time), hands_xy_);
    second_com_ = off_hands.root_position + ComOffset(off_hands);
    landing_search_from = events_.hands_up_time + 0.1;
  }

  // Landing: the first instant after the flight's middle when a sole touches.
  if (LowestSoleHeight(InFlight(landing_search_from)) <= 0) {
    throw LogicError("synth: body below the floor in mid-flight");
  }
  events_.landing_time = FirstTouch(landing_search_from, 3.0 * nominal_flight_ + 1.0,
                                    [&](double t) { return LowestSoleHeight(InFlight(t)); });
  landed_absorb_ = events_.landing_time + 0.25;
  events_.end_time = landed_absorb_ + 0.55;
  // After the timeline is complete: ShapeAt(landing) depends on it.
  landing_support_xy_ = SupportPointXy(InFlight(events_.landing_time));
  duration_ = events_.end_time + 0.4;
}

template <typename Height>
double SkillMotion::FirstTouch(double from, double limit, Height&& height) const {
  double lo = from;
  double hi = from;
  while (height(hi) > 0) {
    lo = hi;
    hi += 0.005;
    TAKEOFF_CHECK(hi < from + limit);
  }
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (height(mid) > 0 ? lo : hi) = mid;
  }
  return hi;
}

Eigen::Vector2d SkillMotion::HandsXy(const Pose& pose) const {
  const SegmentPoses segments = ForwardKinematics(skeleton_, pose);
  Eigen::Vector3d mid = Eigen::Vector3d::Zero();
  for (Segment hand : {Segment::kLeftHand, Segment::kRightHand}) {
    mid += 0.5 * PointInWorld(segments, hand, skeleton_.geometry(hand).spine_end);
  }
  return mid.head<2>();
}

Pose SkillMotion::PlantedOnHands(Pose pose, const Eigen::Vector2d& hands_xy) const {
  pose.root_position.setZero();
  const Eigen::Vector2d hands = HandsXy(pose);
  const double lowest = LowestHandHeight(pose);
  pose.root_position = Eigen::Vector3d(hands_xy.x() - hands.x(), hands_xy.y() - hands.y(), -lowest);
  return pose;
}

Eigen::Vector2d SkillMotion::RotationAt(double t) const {
  const SkillParameters& s = parameters_;
  if (t < events_.takeoff_time) return Eigen::Vector2d::Zero();
  auto in_air = [&](double at) -> Eigen::Vector2d {
    if (hand_support_) {
      // Constant rate through the first flight and the hand support, then
      // the rest of the turn, complete before the feet come down.
      if (at < events_.hands_up_time) {
        return Eigen::Vector2d(somersault_rate_ * (at - events_.takeoff_time), 0.0);
      }
      const double x = (at - events_.hands_up_time) / (0.75 * second_flight_nominal_);
      return Eigen::Vector2d(rotation_hands_up_ + (s.somersault - rotation_hands_up_) * Smoothstep(x), 0.0);
    }
    // Most of the rotation while the body is compact, complete before landing.
    const double x = (at - events_.takeoff_time) / nominal_flight_;
    return Eigen::Vector2d(s.somersault * Smoothstep((x - 0.05) / 0.85),
                           s.twist * Smoothstep((x - 0.15) / 0.65));
  };
  if (t < events_.landing_time) return in_air(t);
  // On the floor again: whatever turn is left is finished while landing.
  const Eigen::Vector2d at_landing = in_air(events_.landing_time);
  const Eigen::Vector2d target(s.somersault, s.twist);
  return at_landing + (target - at_landing) * Smoothstep((t - events_.landing_time) / 0.25);
}

Pose SkillMotion::ShapeAt(double t) const {
  const SkillParameters& s = parameters_;
  const JointVector stand = Standing().angles();
  const JointVector crouch = Crouch(RadToDeg(s.crouch_depth), s.arm_swing).angles();
  const JointVector takeoff = Takeoff(s.arm_swing).angles();
  const JointVector shape = FlightShape(s).angles();
  const JointVector landing = Landing().angles();
  const JointVector absorb = Absorb().angles();

  Pose pose;
  double somersault = 0.0;
  double twist = 0.0;
  const double t_to = events_.takeoff_time;
  // While the constructor searches for the landing, the flight has no end yet.
  const double t_land = events_.landing_time > 0 ? events_.landing_time : 1e9;
  if (t < s.stand_time) {
    pose.joint_angles = stand;
  } else if (t < crouch_start_) {
    // Run-up: alternating leg and arm swing.
    const double phase = 2.0 * M_PI * (t - s.stand_time) / 0.7;
    const double ramp = Smoothstep((t - s.stand_time) / 0.25);
    const double swing = std::sin(phase) * ramp;
    pose.joint_angles = stand;
    pose.angle(Dof::kLeftHipFlexion) = DegToRad(35) * swing;
    pose.angle(Dof::kRightHipFlexion) = -DegToRad(35) * swing;
    pose.angle(Dof::kLeftKneeFlexion) = DegToRad(5 + 55 * std::max(0.0, -swing));
    pose.angle(Dof::kRightKneeFlexion) = DegToRad(5 + 55 * std::max(0.0, swing));
    pose.angle(Dof::kLeftShoulderFlexion) = -DegToRad(30) * swing;
    pose.angle(Dof::kRightShoulderFlexion) = DegToRad(30) * swing;
    pose.angle(Dof::kLeftElbowFlexion) = pose.angle(Dof::kRightElbowFlexion) = DegToRad(60);
  } else if (t < crouch_bottom_) {
    pose.joint_angles = Blend(HasRunUp(s.skill) ? ShapeAt(crouch_start_ - 1e-9).joint_angles : stand,
                              crouch, Smoothstep((t - crouch_start_) / (crouch_bottom_ - crouch_start_)));
  } else if (t < t_to) {
    pose.joint_angles =
        Blend(crouch, takeoff, Smoothstep((std::min(t, t_to) - crouch_bottom_) / (t_to - crouch_bottom_)));
  } else if (t < t_land && hand_support_) {
    const JointVector snap = KeyPose()
                                 .Both(Dof::kLeftShoulderFlexion, Dof::kRightShoulderFlexion, 170)
                                 .Both(Dof::kLeftHipFlexion, Dof::kRightHipFlexion, 35)
                                 .Set(Dof::kLumbarFlexion, 10)
                                 .Both(Dof::kLeftAnkleDorsiflexion, Dof::kRightAnkleDorsiflexion, -30)
                                 .angles();
    if (t < events_.hands_down_time) {
      pose.joint_angles = Blend(takeoff, shape, Smoothstep((t - t_to) / (0.5 * first_flight_nominal_)));
    } else if (t < events_.hands_up_time) {
      pose.joint_angles = Blend(shape, snap, Smoothstep((t - events_.hands_down_time) /
                                                        (events_.hands_up_time - events_.hands_down_time)));
    } else {
      pose.joint_angles = Blend(snap, landing, Smoothstep((t - events_.hands_up_time) /
                                                          (0.8 * second_flight_nominal_)));
    }
  } else if (t < t_land) {
    const double u = (t - t_to) / nominal_flight_;  // 0 at take-off, ~1 at landing
    if (u < 0.3) {
      pose.joint_angles = Blend(takeoff, shape, Smoothstep(u / 0.3));
    } else if (u < 0.62) {
      pose.joint_angles = shape;
    } else {
      pose.joint_angles = Blend(shape, landing, Smoothstep((u - 0.62) / 0.3));
    }
  } else if (t < landed_absorb_) {
    // From the shape the flight ended in (continuous at touch-down).
    const JointVector touchdown = ShapeAt(t_land - 1e-9).joint_angles;
    pose.joint_angles = Blend(touchdown, absorb, Smoothstep((t - t_land) / (landed_absorb_ - t_land)));
  } else {
    pose.joint_angles = Blend(absorb, stand, Smoothstep((t - landed_absorb_) / (events_.end_time - landed_absorb_)));
  }
  const Eigen::Vector2d rotation_angles = RotationAt(t);
  somersault = rotation_angles[0];
  twist = rotation_angles[1];
  ClampToLimits(&pose);
  // Body orientation: facing (yaw), then somersault about the body's lateral
  // axis (+x, right: positive = backward), then twist about its long axis.
  const Eigen::Quaterniond rotation =
      Eigen::AngleAxisd(s.facing, Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(somersault, Eigen::Vector3d::UnitX()) *
      Eigen::AngleAxisd(twist, Eigen::Vector3d::UnitZ());
  const Eigen::AngleAxisd axis_angle(rotation);
  pose.root_rotation = axis_angle.axis() * axis_angle.angle();
  return pose;
}

double SkillMotion::LowestSoleHeight(const Pose& pose) const {
  const SegmentPoses segments = ForwardKinematics(skeleton_, pose);
  double lowest = std::numeric_limits<double>::max();
  for (Segment foot : {Segment::kLeftFoot, Segment::kRightFoot}) {
    for (const Eigen::Vector3d& p : SolePointsInFoot(skeleton_)) {
      lowest = std::min(lowest, PointInWorld(segments, foot, p).z());
    }
  }
  return lowest;
}

double SkillMotion::LowestHandHeight(const Pose& pose) const {
  const SegmentPoses segments = ForwardKinematics(skeleton_, pose);
  double lowest = std::numeric_limits<double>::max();
  for (Segment hand : {Segment::kLeftHand, Segment::kRightHand}) {
    lowest = std::min(lowest, PointInWorld(segments, hand, skeleton_.geometry(hand).spine_end).z());
  }
  return lowest;
}

Eigen::Vector2d SkillMotion::SupportPointXy(const Pose& pose) const {
  const Keypoints k = KeypointsFromPose(skeleton_, pose);
  const Eigen::Vector3d mid =
      0.5 * (k[static_cast<int>(Keypoint::kLeftToe)] + k[static_cast<int>(Keypoint::kRightToe)]);
  return mid.head<2>();
}

Eigen::Vector3d SkillMotion::ComOffset(const Pose& pose) const {
  return masses_.CenterOfMass(ForwardKinematics(skeleton_, pose)) - pose.root_position;
}

Pose SkillMotion::Planted(Pose pose, const Eigen::Vector2d& support_xy) const {
  pose.root_position.setZero();
  const Eigen::Vector2d support = SupportPointXy(pose);
  const double lowest = LowestSoleHeight(pose);
  pose.root_position = Eigen::Vector3d(support_xy.x() - support.x(), support_xy.y() - support.y(),
                                       -lowest);
  return pose;
}

Pose SkillMotion::InFlight(double t) const {
  Pose pose = ShapeAt(t);
  pose.root_position.setZero();
  const bool second = InSecondFlight(t);
  const double tau = t - (second ? events_.hands_up_time : events_.takeoff_time);
  const Eigen::Vector3d& origin = second ? second_com_ : events_.takeoff_com;
  const Eigen::Vector3d& velocity = second ? second_velocity_ : events_.takeoff_velocity;
  const Eigen::Vector3d com =
      origin + velocity * tau - Eigen::Vector3d(0, 0, 0.5 * kGravity * tau * tau);
  pose.root_position = com - ComOffset(pose);
  return pose;
}

Pose SkillMotion::PoseAt(double t) const {
  t = std::clamp(t, 0.0, duration_);
  if (OnHands(t)) return PlantedOnHands(ShapeAt(t), hands_xy_);
  if (t >= events_.takeoff_time && t < events_.landing_time) return InFlight(t);
  if (t < events_.takeoff_time) {
    Eigen::Vector2d support = takeoff_support_xy_;
    if (t < crouch_start_ && approach_time_ > 0 && t > parameters_.stand_time) {
      const Eigen::Vector2d forward(-std::sin(parameters_.facing), std::cos(parameters_.facing));
      support = parameters_.start_xy +
                forward * parameters_.run_up_speed * (t - parameters_.stand_time);
    } else if (t <= parameters_.stand_time && approach_time_ > 0) {
      support = parameters_.start_xy;
    }
    return Planted(ShapeAt(t), support);
  }
  return Planted(ShapeAt(t), landing_support_xy_);
}

io::Phase SkillMotion::PhaseAt(double t) const {
  if (t < parameters_.stand_time) return Phase::kStand;
  if (t < crouch_start_) return Phase::kApproach;
  if (t < crouch_bottom_) return Phase::kCrouch;
  if (t < events_.takeoff_time) return Phase::kTakeoff;
  if (OnHands(t)) return Phase::kOther;  // hand support of a flic-flac
  if (t < events_.landing_time) return Phase::kFlight;
  if (t < events_.end_time) return Phase::kLanding;
  return Phase::kStand;
}

Eigen::Vector3d SkillMotion::ComAt(double t) const {
  const Pose pose = PoseAt(t);
  return masses_.CenterOfMass(ForwardKinematics(skeleton_, pose));
}

}  // namespace takeoff::synth
