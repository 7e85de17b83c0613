#pragma once

// What a synthetic clip shows: the athlete's pose at any time, the phase,
// and the exact truth of its jumps. Two kinds exist:
//   AuthoredMotion (skill_motion.h wrapped here): exact ballistic physics;
//   CapturedMotion (captured_motion.h): real motion capture, retargeted.
// To add a kind, implement this interface and construct it in WriteClip().

#include <memory>
#include <vector>

#include "takeoff/body/mass_model.h"
#include "takeoff/body/skeleton.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/synth/skill_motion.h"

namespace takeoff::synth {

class ClipMotion {
 public:
  virtual ~ClipMotion() = default;
  // Seconds from the first to the last pose.
  virtual double duration() const = 0;
  // Pose at time t in [0, duration()].
  virtual Pose PoseAt(double t) const = 0;
  // Phase at time t.
  virtual io::Phase PhaseAt(double t) const = 0;
  // The jumps entries (every field of formats.md) for a clip of `frames`
  // frames at `fps`.
  virtual std::vector<io::JumpRecord> TruthJumps(double fps, int frames) const = 0;
};

// Somersault (+ backward, about the lateral axis the pelvis had at t0, fixed
// in space) and twist (+ to the left, about the pelvis's longitudinal axis)
// from t0 to t1, radians: Yeadon's somersault-tilt-twist decomposition,
// unwrapped over 1 ms steps.
Eigen::Vector2d IntegratedRotation(const ClipMotion& motion, double t0, double t1);

// Largest angle between the thighs over [t0, t1], degrees (2 ms steps).
double MaxSplitDeg(const ClipMotion& motion, const Skeleton& skeleton, double t0, double t1);

// What-if rows for a take-off at `speed` from COM height h0 landing at h1,
// every 5 degrees from 0 to 90, same speed.
std::vector<io::WhatIfRecord> SameSpeedWhatIf(double speed, double h0, double h1);

// Authored skill motion (SkillMotion) as a ClipMotion.
class AuthoredMotion final : public ClipMotion {
 public:
  AuthoredMotion(const SkillParameters& parameters, const Skeleton& skeleton,
                 const MassModel& masses);
  double duration() const override { return motion_.duration(); }
  Pose PoseAt(double t) const override { return motion_.PoseAt(t); }
  io::Phase PhaseAt(double t) const override { return motion_.PhaseAt(t); }
  std::vector<io::JumpRecord> TruthJumps(double fps, int frames) const override;
  const SkillMotion& skill_motion() const { return motion_; }

 private:
  Skeleton skeleton_;
  SkillMotion motion_;
};

}  // namespace takeoff::synth
