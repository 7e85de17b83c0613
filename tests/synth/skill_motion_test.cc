#include "takeoff/synth/skill_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "takeoff/body/anthropometry.h"

namespace takeoff::synth {
namespace {

using io::Skill;

constexpr Skill kSkills[] = {Skill::kStraightJump,   Skill::kTuckJump,      Skill::kPikeJump,
                             Skill::kStraddleJump,   Skill::kSplitLeap,     Skill::kStandingLongJump,
                             Skill::kBackTuckSalto,  Skill::kFlicFlac,      Skill::kTwistingSalto};

struct Fixture {
  explicit Fixture(Skill skill, uint32_t seed, Sex sex = Sex::kFemale, double stature = 1.65)
      : athlete{stature, 22.0 * stature * stature, sex},
        skeleton(DefaultDimensions(athlete)),
        masses(athlete, skeleton) {
    std::mt19937 rng(seed);
    parameters = SampleSkillParameters(skill, &rng);
    parameters.start_xy = Eigen::Vector2d(0, 5);
    motion.emplace(parameters, skeleton, masses);
  }
  Athlete athlete;
  Skeleton skeleton;
  MassModel masses;
  SkillParameters parameters;
  std::optional<SkillMotion> motion;
};

// Least-squares fit of a*t^2 + b*t + c; returns the largest residual.
double ParabolaResidual(const std::vector<double>& t, const std::vector<double>& z, double* a) {
  Eigen::MatrixXd design(t.size(), 3);
  Eigen::VectorXd rhs(t.size());
  for (size_t i = 0; i < t.size(); ++i) {
    design.row(i) << t[i] * t[i], t[i], 1.0;
    rhs[i] = z[i];
  }
  const Eigen::Vector3d coefficients = design.colPivHouseholderQr().solve(rhs);
  *a = coefficients[0];
  return (design * coefficients - rhs).cwiseAbs().maxCoeff();
}

TEST(SkillMotion, FlightComFollowsTheBallisticParabolaForEverySkill) {
  for (Skill skill : kSkills) {
    for (uint32_t seed : {1u, 2u}) {
      Fixture f(skill, seed);
      const JumpEvents& e = f.motion->events();
      // One arc, or for a flic-flac the two arcs on either side of the hands.
      std::vector<std::pair<double, double>> arcs = {{e.takeoff_time, e.landing_time}};
      if (skill == Skill::kFlicFlac) {
        ASSERT_GT(e.hands_down_time, e.takeoff_time);
        arcs = {{e.takeoff_time, e.hands_down_time}, {e.hands_up_time, e.landing_time}};
      }
      for (const auto& [begin, end] : arcs) {
        std::vector<double> t, x, z;
        for (double s = begin; s < end; s += 0.004) {
          const Eigen::Vector3d com = f.motion->ComAt(s);
          t.push_back(s - begin);
          x.push_back(com.x());
          z.push_back(com.z());
        }
        ASSERT_GT(t.size(), 20u) << io::kSkillNames[static_cast<int>(skill)];
        double a = 0;
        EXPECT_LT(ParabolaResidual(t, z, &a), 1e-3) << io::kSkillNames[static_cast<int>(skill)];
        EXPECT_NEAR(a, -kGravity / 2, 1e-3) << io::kSkillNames[static_cast<int>(skill)];
        double ax = 0;
        EXPECT_LT(ParabolaResidual(t, x, &ax), 1e-3);
        EXPECT_NEAR(ax, 0.0, 1e-3);
      }
      // The COM starts where the events say, at the take-off velocity.
      EXPECT_LT((f.motion->ComAt(e.takeoff_time) - e.takeoff_com).norm(), 1e-6);
      EXPECT_GT(e.landing_time, e.takeoff_time + 0.2);
    }
  }
}

TEST(SkillMotion, ApexHeightIsVzSquaredOverTwoG) {
  for (Skill skill : kSkills) {
    Fixture f(skill, 5);
    const JumpEvents& e = f.motion->events();
    double apex = -1;
    const double arc_end = skill == Skill::kFlicFlac ? e.hands_down_time : e.landing_time;
    for (double s = e.takeoff_time; s < arc_end; s += 0.0005) {
      apex = std::max(apex, f.motion->ComAt(s).z());
    }
    const double vz = e.takeoff_velocity.z();
    EXPECT_NEAR(apex - e.takeoff_com.z(), vz * vz / (2 * kGravity), 1e-3)
        << io::kSkillNames[static_cast<int>(skill)];
  }
}

TEST(SkillMotion, FeetAreOnTheFloorBeforeTakeoffAndAtLanding) {
  for (Skill skill : kSkills) {
    Fixture f(skill, 3);
    const JumpEvents& e = f.motion->events();
    for (double s : {0.0, e.takeoff_time - 1e-4, e.landing_time + 1e-4, f.motion->duration()}) {
      const Keypoints k = KeypointsFromPose(f.skeleton, f.motion->PoseAt(s));
      const double lowest = std::min({k[static_cast<int>(Keypoint::kLeftToe)].z(),
                                      k[static_cast<int>(Keypoint::kRightToe)].z(),
                                      k[static_cast<int>(Keypoint::kLeftAnkle)].z(),
                                      k[static_cast<int>(Keypoint::kRightAnkle)].z()});
      EXPECT_LT(lowest, 0.1) << io::kSkillNames[static_cast<int>(skill)] << " t=" << s;
      EXPECT_GT(lowest, 0.0) << io::kSkillNames[static_cast<int>(skill)] << " t=" << s;
    }
    // In mid-flight the feet are clear of the floor.
    const Keypoints mid = KeypointsFromPose(
        f.skeleton, f.motion->PoseAt(0.5 * (e.takeoff_time + e.landing_time)));
    EXPECT_GT(std::min(mid[static_cast<int>(Keypoint::kLeftToe)].z(),
                       mid[static_cast<int>(Keypoint::kRightToe)].z()),
              0.05);
  }
}

TEST(SkillMotion, BodyIsContinuousAtEveryContactChange) {
  for (Skill skill : kSkills) {
    Fixture f(skill, 6);
    const JumpEvents& e = f.motion->events();
    std::vector<double> changes = {e.takeoff_time, e.landing_time};
    if (skill == Skill::kFlicFlac) changes.insert(changes.end(), {e.hands_down_time, e.hands_up_time});
    for (double t : changes) {
      const Keypoints before = KeypointsFromPose(f.skeleton, f.motion->PoseAt(t - 1e-7));
      const Keypoints after = KeypointsFromPose(f.skeleton, f.motion->PoseAt(t + 1e-7));
      for (int k = 0; k < kNumKeypoints; ++k) {
        ASSERT_LT((before[k] - after[k]).norm(), 1e-3) << (before[k] - after[k]).transpose()
            << io::kSkillNames[static_cast<int>(skill)] << " keypoint " << k << " at t=" << t;
      }
    }
    // The landing COM lies on the flight's parabola.
    if (skill != Skill::kFlicFlac) {
      const double flight = e.landing_time - e.takeoff_time;
      const Eigen::Vector3d on_parabola = e.takeoff_com + e.takeoff_velocity * flight -
                                          Eigen::Vector3d(0, 0, 0.5 * kGravity * flight * flight);
      EXPECT_LT((f.motion->ComAt(e.landing_time) - on_parabola).norm(), 1e-3)
          << io::kSkillNames[static_cast<int>(skill)];
    }
  }
}

TEST(SkillMotion, JointAnglesStayWithinAnatomicalLimits) {
  for (Skill skill : kSkills) {
    Fixture f(skill, 4);
    for (double s = 0; s < f.motion->duration(); s += 0.01) {
      ASSERT_TRUE(WithinLimits(f.motion->PoseAt(s), 1e-9))
          << io::kSkillNames[static_cast<int>(skill)] << " t=" << s;
    }
  }
}

// Rotation of the trunk (pelvis -> neck) in the sagittal plane, unwrapped.
double TrunkRotationDeg(const Fixture& f, double t0, double t1) {
  const double facing = f.parameters.facing;
  const Eigen::Vector3d forward(-std::sin(facing), std::cos(facing), 0);
  double previous = 0, total = 0;
  bool first = true;
  for (double s = t0; s <= t1; s += 0.002) {
    const Keypoints k = KeypointsFromPose(f.skeleton, f.motion->PoseAt(s));
    const Eigen::Vector3d axis = k[static_cast<int>(Keypoint::kNeck)] - k[static_cast<int>(Keypoint::kPelvis)];
    // Backward rotation tips the head towards -forward.
    const double angle = std::atan2(-axis.dot(forward), axis.z());
    if (!first) total += std::remainder(angle - previous, 2 * M_PI);
    previous = angle;
    first = false;
  }
  return total * 180 / M_PI;
}

TEST(SkillMotion, BackTuckSaltoRotatesOnceBackward) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    Fixture f(Skill::kBackTuckSalto, seed);
    const JumpEvents& e = f.motion->events();
    EXPECT_NEAR(TrunkRotationDeg(f, e.takeoff_time, e.landing_time), 360.0, 20.0) << "seed " << seed;
  }
  Fixture jump(Skill::kStraightJump, 1);
  EXPECT_NEAR(TrunkRotationDeg(jump, jump.motion->events().takeoff_time,
                               jump.motion->events().landing_time),
              0.0, 20.0);
}

TEST(SkillMotion, FlicFlacLandsOnTheHandsBetweenTwoFlights) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    Fixture f(Skill::kFlicFlac, seed);
    const JumpEvents& e = f.motion->events();
    ASSERT_LT(e.takeoff_time, e.hands_down_time);
    ASSERT_LT(e.hands_down_time, e.hands_up_time);
    ASSERT_LT(e.hands_up_time, e.landing_time);
    const double on_hands = 0.5 * (e.hands_down_time + e.hands_up_time);
    EXPECT_EQ(f.motion->PhaseAt(on_hands), io::Phase::kOther);
    const Keypoints k = KeypointsFromPose(f.skeleton, f.motion->PoseAt(on_hands));
    // Upside down: wrists near the floor, feet high above it.
    EXPECT_LT(std::min(k[static_cast<int>(Keypoint::kLeftWrist)].z(),
                       k[static_cast<int>(Keypoint::kRightWrist)].z()),
              0.25);
    EXPECT_GT(k[static_cast<int>(Keypoint::kLeftToe)].z(), 1.0);
    // A whole backward turn from feet to feet, upright at the end.
    EXPECT_NEAR(TrunkRotationDeg(f, e.takeoff_time, f.motion->duration()), 360.0, 20.0) << seed;
  }
}

TEST(SkillMotion, SameSeedGivesTheSameMotion) {
  Fixture a(Skill::kSplitLeap, 9), b(Skill::kSplitLeap, 9), c(Skill::kSplitLeap, 10);
  EXPECT_EQ(a.motion->events().takeoff_time, b.motion->events().takeoff_time);
  EXPECT_EQ(a.motion->PoseAt(1.0).ToVector(), b.motion->PoseAt(1.0).ToVector());
  EXPECT_NE(a.motion->events().takeoff_velocity, c.motion->events().takeoff_velocity);
}

}  // namespace
}  // namespace takeoff::synth
