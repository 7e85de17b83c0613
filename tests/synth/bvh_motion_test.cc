#include "takeoff/synth/bvh_motion.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "takeoff/body/anthropometry.h"
#include "takeoff/core/error.h"
#include "takeoff/synth/captured_motion.h"

namespace takeoff::synth {
namespace {

// Ten standing forward jumps, CMU trial 01_01, from Debian's assimp-testmodels.
const char* kCmuJumps = "/usr/share/assimp/models/BVH/01_01.bvh";

bool Available(const char* path) {
  if (FILE* f = std::fopen(path, "r")) {
    std::fclose(f);
    return true;
  }
  return false;
}

struct Take {
  explicit Take(int from, int to) : motion(io::ReadBvh(kCmuJumps)) {
    options.from_frame = from;
    options.to_frame = to;
    Athlete athlete = Athlete::Default(Sex::kMale);
    athlete.stature = EstimateStature(motion);
    skeleton.emplace(BvhDimensions(motion, DefaultDimensions(athlete)));
    masses.emplace(athlete, *skeleton);
    retargeted = RetargetBvh(motion, *skeleton, options);
  }
  io::BvhMotion motion;
  BvhRetargetOptions options;
  std::optional<Skeleton> skeleton;
  std::optional<MassModel> masses;
  RetargetedMotion retargeted;
};

TEST(RetargetBvh, FitsTheCmuJointsWithinCentimetres) {
  if (!Available(kCmuJumps)) GTEST_SKIP() << "assimp-testmodels not installed";
  const Take take(100, 420);
  ASSERT_EQ(take.retargeted.poses.size(), 321u);
  EXPECT_LT(take.retargeted.mean_keypoint_error_m, 0.03);
  EXPECT_LT(take.retargeted.max_keypoint_error_m, 0.10);
  for (const Pose& pose : take.retargeted.poses) ASSERT_TRUE(WithinLimits(pose, 1e-9));
  // An adult, from the leg length.
  EXPECT_GT(EstimateStature(take.motion), 1.5);
  EXPECT_LT(EstimateStature(take.motion), 2.0);
}

TEST(CapturedMotion, FindsTheRealStandingJump) {
  if (!Available(kCmuJumps)) GTEST_SKIP() << "assimp-testmodels not installed";
  Take take(100, 420);
  const CapturedMotion motion(std::move(take.retargeted), *take.skeleton, *take.masses,
                              Eigen::Vector2d(0, 5), io::Skill::kStandingLongJump);
  const auto jumps = motion.TruthJumps(30.0, static_cast<int>(motion.duration() * 30) + 1);
  ASSERT_EQ(jumps.size(), 1u);
  const io::JumpRecord& jump = jumps[0];
  EXPECT_GT(jump.flight_time_s, 0.25);
  EXPECT_LT(jump.flight_time_s, 0.6);
  EXPECT_GT(jump.distance_m, 0.2);
  EXPECT_GT(jump.height_m, 0.05);
  EXPECT_LT(std::abs(jump.somersault_deg), 45.0);
  EXPECT_EQ(motion.PhaseAt(0.5 * (jump.takeoff_time_s + jump.landing_time_s)), io::Phase::kFlight);
  // Placed on the floor: nothing below it, the feet on it at the start.
  const Keypoints start = KeypointsFromPose(*take.skeleton, motion.PoseAt(0));
  EXPECT_LT(start[static_cast<int>(Keypoint::kLeftAnkle)].z(), 0.2);
}

TEST(BvhKeypoints, NeedsTheCmuJointNames) {
  const char* text =
      "HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 6 Xposition Yposition Zposition "
      "Zrotation Yrotation Xrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n}\nMOTION\nFrames: 1\n"
      "Frame Time: 0.01\n0 0 0 0 0 0\n";
  const io::BvhMotion motion = io::ParseBvh(text, "tiny.bvh", io::BvhReadOptions{1.0});
  EXPECT_THROW(BvhKeypoints(motion, 0), InputError);
}

}  // namespace
}  // namespace takeoff::synth
