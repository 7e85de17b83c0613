#include "takeoff/motion/motion_vector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "takeoff/core/error.h"

namespace takeoff {
namespace {

constexpr double kG = 9.81;

// A rigid body spinning about world y at `spin_radps` while its COM flies a
// ballistic arc; keypoints are body-fixed offsets from the COM.
BodySeries SpinningBallisticSeries(int num_frames, double fps, double spin_radps, int num_angles) {
  BodySeries series;
  series.fps = fps;
  series.joint_angles_rad = Eigen::MatrixXd::Zero(num_angles, num_frames);
  for (int f = 0; f < num_frames; ++f) {
    const double t = f / fps;
    BodySample s;
    s.time_s = t;
    s.valid = true;
    s.com_in_world = Eigen::Vector3d(0.5 * t, 1.0 + 0.2 * t, 1.0 + 4.0 * t - 0.5 * kG * t * t);
    const Eigen::Matrix3d world_from_body =
        Eigen::AngleAxisd(spin_radps * t, Eigen::Vector3d::UnitY()).toRotationMatrix();
    for (int k = 0; k < kNumKeypoints; ++k) s.keypoints_in_world[k] = s.com_in_world;
    auto place = [&](Keypoint k, const Eigen::Vector3d& offset) {
      s.keypoints_in_world[static_cast<int>(k)] = s.com_in_world + world_from_body * offset;
    };
    place(Keypoint::kPelvis, {0.0, 0.0, -0.1});
    place(Keypoint::kNeck, {0.0, 0.0, 0.45});
    place(Keypoint::kLeftHip, {0.0, 0.09, -0.1});
    place(Keypoint::kRightHip, {0.0, -0.09, -0.1});
    s.principal_axis = world_from_body * Eigen::Vector3d::UnitZ();
    for (int a = 0; a < num_angles; ++a) series.joint_angles_rad(a, f) = 0.1 * a + 0.3 * t;
    series.samples.push_back(s);
  }
  return series;
}

TEST(MotionVectorLayout, HasElevenValuesPlusTheJointAngles) {
  const MotionVectorLayout layout(32);
  EXPECT_EQ(layout.size(), 43);
  EXPECT_EQ(layout.RootPosition(), 32);
  EXPECT_EQ(layout.RootOrientation(), 35);
  EXPECT_EQ(layout.Com(), 38);
  EXPECT_EQ(layout.PrincipalAxis(), 41);
  EXPECT_THROW(MotionVectorLayout(-1), InvalidOptions);
}

TEST(ComputeMotionSeries, UnwrapsOrientationThroughARepeatedSomersault) {
  const double fps = 60.0;
  const double spin_radps = 12.0;  // well over 2π during the series
  const BodySeries series = SpinningBallisticSeries(90, fps, spin_radps, 32);
  const MotionSeries motion =
      ComputeMotionSeries(series, {.half_window = 3, .polynomial_order = 2});
  const MotionVectorLayout& layout = motion.layout;
  ASSERT_EQ(layout.num_joint_angles(), 32);
  const SignalDerivatives& d = motion.derivatives;
  for (int f = 0; f < series.size(); ++f) {
    const double t = f / fps;
    ASSERT_TRUE(d.valid[f]);
    // Orientation: rotation vector (0, ωt, 0) beyond π, derivative ω.
    ASSERT_NEAR(d.value(layout.RootOrientation() + 1, f), spin_radps * t, 1e-6) << f;
    ASSERT_NEAR(d.first(layout.RootOrientation() + 1, f), spin_radps, 1e-5) << f;
    // COM: ballistic, second derivative -g.
    ASSERT_NEAR(d.second(layout.Com() + 2, f), -kG, 1e-6) << f;
    ASSERT_NEAR(d.first(layout.Com() + 0, f), 0.5, 1e-8) << f;
    // Principal axis tilts about world y: beta = asin(sin ωt) is not
    // smooth, but alpha stays 0 and the joint angles are ramps.
    ASSERT_NEAR(d.first(layout.JointAngles() + 5, f), 0.3, 1e-8);
  }
}

TEST(ComputeMotionSeries, LostFramesHaveNoVector) {
  BodySeries series = SpinningBallisticSeries(30, 30.0, 2.0, 0);
  series.samples[10].valid = false;
  series.samples[10].com_in_world.setConstant(std::nan(""));
  const MotionSeries motion =
      ComputeMotionSeries(series, {.half_window = 2, .polynomial_order = 2});
  EXPECT_FALSE(motion.derivatives.valid[10]);
  EXPECT_TRUE(motion.derivatives.value.allFinite());
  EXPECT_NEAR(motion.derivatives.second(motion.layout.Com() + 2, 9), -kG, 1e-6);
  EXPECT_NEAR(motion.derivatives.second(motion.layout.Com() + 2, 11), -kG, 1e-6);
}

TEST(LiveMotionVector, MatchesTheExactDerivativesOnAQuadraticMotion) {
  const double fps = 60.0;
  const BodySeries series = SpinningBallisticSeries(40, fps, 3.0, 4);
  const MotionVectorLayout layout(4);
  LiveMotionVector live(layout, {.history_frames = 6, .polynomial_order = 2}, fps);
  for (int f = 0; f < series.size(); ++f) {
    ASSERT_TRUE(live.Update(series.samples[f], series.joint_angles_rad.col(f)));
    if (f < 2) continue;
    const CausalDifferentiator& d = live.differentiator();
    ASSERT_NEAR(d.second()(layout.Com() + 2), -kG, 1e-5);
    ASSERT_NEAR(d.first()(layout.RootOrientation() + 1), 3.0, 1e-6);
    ASSERT_NEAR(d.first()(layout.JointAngles() + 2), 0.3, 1e-8);
  }
}

}  // namespace
}  // namespace takeoff
