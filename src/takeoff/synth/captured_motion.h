#pragma once

// Real motion capture as a synthetic clip's motion: a retargeted BVH
// placed on the floor, with truth from the real motion (not authored
// physics). The lowest point of the whole take is put on the floor; contact
// is a heel, toe or fingertip within 12 cm of it moving slower than 0.8 m/s
// (real takes do not keep one floor height to the centimetre); a flight is
// at least 0.15 s without contact. Take-off and landing instants interpolate
// the stillness margin's sign change between mocap samples (120 Hz for CMU);
// the take-off velocity comes from a least-squares ballistic fit (g = 9.81)
// of the COM over the flight; height, peak and distance come from the COM
// itself.

#include <vector>

#include "takeoff/body/mass_model.h"
#include "takeoff/synth/bvh_motion.h"
#include "takeoff/synth/clip_motion.h"

namespace takeoff::synth {

class CapturedMotion final : public ClipMotion {
 public:
  // `retargeted` as RetargetBvh returned it; the take is moved so that its
  // mean root position is above `centre_xy` and its lowest point is on the floor.
  CapturedMotion(RetargetedMotion retargeted, const Skeleton& skeleton, const MassModel& masses,
                 const Eigen::Vector2d& centre_xy, io::Skill skill);

  double duration() const override { return retargeted_.duration(); }
  Pose PoseAt(double t) const override;
  io::Phase PhaseAt(double t) const override;
  std::vector<io::JumpRecord> TruthJumps(double fps, int frames) const override;

  // Horizontal travel of the root from the first to the last sample.
  Eigen::Vector2d Travel() const;

 private:
  struct Flight {
    int first = 0;  // first sample without contact
    int last = 0;   // last sample without contact
    double takeoff_time = 0;
    double landing_time = 0;
  };

  RetargetedMotion retargeted_;
  Skeleton skeleton_;
  MassModel masses_;
  io::Skill skill_;
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
  std::vector<double> contact_height_;  // per sample: > 0 when a point is on the floor
  std::vector<Eigen::Vector3d> com_;    // per sample, world
  std::vector<io::Phase> phase_;        // per sample
  std::vector<Flight> flights_;
};

}  // namespace takeoff::synth
