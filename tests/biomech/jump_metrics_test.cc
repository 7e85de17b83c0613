#include "takeoff/biomech/jump_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "takeoff/biomech/analysis.h"
#include "takeoff/core/error.h"
#include "tests/biomech/synthetic_jump.h"

namespace takeoff {
namespace {

using testing::MakeSyntheticSeries;
using testing::SyntheticJumpSpec;
using testing::SyntheticSeriesSpec;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double AngleOf(const Eigen::Vector3d& v) { return std::atan2(v.z(), v.head<2>().norm()); }

// Runs the whole analysis with default options.
JumpAnalysis Analyze(const BodySeries& series) { return AnalyzeJumps(series, {}); }

TEST(MeasureJumps, RecoversTheExactTakeoffWithoutNoise) {
  const auto synthetic = MakeSyntheticSeries({});
  const JumpAnalysis analysis = Analyze(synthetic.series);
  ASSERT_EQ(analysis.jumps.size(), 1u) << analysis.message;
  const JumpMetrics& jump = analysis.jumps[0];
  const auto& truth = synthetic.truth[0];
  const double frame_s = 1.0 / synthetic.series.fps;
  EXPECT_EQ(jump.takeoff_frame, truth.takeoff_frame);
  EXPECT_EQ(jump.landing_frame, truth.landing_frame);
  EXPECT_NEAR(jump.takeoff_time_s, truth.takeoff_time_s, 0.02 * frame_s);
  EXPECT_NEAR(jump.landing_time_s, truth.landing_time_s, 0.02 * frame_s);
  EXPECT_NEAR(jump.flight_time_s, truth.flight_time_s, 0.04 * frame_s);
  EXPECT_LT((jump.takeoff_velocity_mps - truth.takeoff_velocity_mps).norm(), 1e-3);
  EXPECT_NEAR(jump.takeoff_speed_mps, truth.takeoff_velocity_mps.norm(), 1e-3);
  EXPECT_NEAR(jump.takeoff_angle_rad * kRadToDeg, AngleOf(truth.takeoff_velocity_mps) * kRadToDeg,
              0.1);
  EXPECT_NEAR(jump.height_m, truth.height_m, 1e-3);
  EXPECT_NEAR(jump.height_from_flight_time_m,
              kStandardGravityMps2 * std::pow(truth.flight_time_s, 2) / 8, 1e-3);
  EXPECT_NEAR(jump.com_peak_height_m, truth.com_peak_height_m, 1e-3);
  EXPECT_NEAR(jump.distance_m, truth.distance_m, 1e-3);
  EXPECT_NEAR(jump.takeoff_com_in_world.z(), truth.takeoff_com_height_m, 1e-3);
  EXPECT_NEAR(jump.landing_com_in_world.z(), truth.landing_com_height_m, 1e-3);
  EXPECT_NEAR(jump.base_of_support_at_takeoff_m, truth.base_of_support_m, 1e-9);
  EXPECT_NEAR(jump.somersault_rad, 0.0, 1e-6);
  EXPECT_NEAR(jump.twist_rad, 0.0, 1e-6);
  EXPECT_FALSE(jump.rests_on_lost_frames);
  EXPECT_EQ(jump.takeoff_method, InstantMethod::kFlightParabola);
  EXPECT_EQ(jump.landing_method, InstantMethod::kFlightParabola);
}

TEST(MeasureJumps, RecoversRandomTakeoffsWithoutNoise) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double fps_choices[] = {30.0, 50.0, 60.0, 120.0};
  double worst_instant_frames = 0.0;
  for (int trial = 0; trial < 60; ++trial) {
    SyntheticSeriesSpec spec;
    spec.fps = fps_choices[trial % 4];
    spec.facing_yaw_rad = 2 * std::numbers::pi * uniform(rng);
    SyntheticJumpSpec jump;
    jump.stand_before_s = 0.5 + 0.3 * uniform(rng);  // random sub-frame phase
    const double speed = 2.5 + 2.0 * uniform(rng);
    const double angle = (35.0 + 50.0 * uniform(rng)) / kRadToDeg;
    const double heading = 2 * std::numbers::pi * uniform(rng);
    jump.takeoff_velocity_mps =
        Eigen::Vector3d(speed * std::cos(angle) * std::cos(heading),
                        speed * std::cos(angle) * std::sin(heading), speed * std::sin(angle));
    jump.push_s = 0.3;
    // Odd trials draw the legs up in flight (landing lower than take-off).
    const bool legs_move = trial % 2 == 1;
    jump.landing_shortening_m = legs_move ? 0.15 * uniform(rng) : 0.0;
    spec.jumps = {jump};
    const auto synthetic = MakeSyntheticSeries(spec);
    const JumpAnalysis analysis = Analyze(synthetic.series);
    ASSERT_EQ(analysis.jumps.size(), 1u) << "trial " << trial << ": " << analysis.message;
    const JumpMetrics& m = analysis.jumps[0];
    const auto& truth = synthetic.truth[0];
    const double frame_s = 1.0 / spec.fps;
    ASSERT_NEAR(m.takeoff_time_s, truth.takeoff_time_s, 0.05 * frame_s) << "trial " << trial;
    // The legs are still being drawn up just before touch-down, which the
    // rigid-feet assumption of the landing instant does not model.
    ASSERT_NEAR(m.landing_time_s, truth.landing_time_s, legs_move ? 0.003 : 0.05 * frame_s)
        << "trial " << trial << " fps " << spec.fps << " v "
        << jump.takeoff_velocity_mps.transpose() << " shortening " << jump.landing_shortening_m
        << " method " << static_cast<int>(m.landing_method) << " landing frame " << m.landing_frame
        << " truth " << truth.landing_frame << " yaw " << spec.facing_yaw_rad;
    // Frames are exact unless the instant lies within its time tolerance
    // (asserted above) of a frame.
    auto near_frame = [&](double t, double tolerance_s) {
      return std::abs(t * spec.fps - std::round(t * spec.fps)) < tolerance_s * spec.fps;
    };
    if (!near_frame(truth.takeoff_time_s, 0.05 * frame_s)) {
      ASSERT_EQ(m.takeoff_frame, truth.takeoff_frame) << "trial " << trial;
    }
    if (!near_frame(truth.landing_time_s, legs_move ? 0.003 : 0.05 * frame_s)) {
      ASSERT_EQ(m.landing_frame, truth.landing_frame) << "trial " << trial;
    }
    worst_instant_frames = std::max({worst_instant_frames,
                                     std::abs(m.takeoff_time_s - truth.takeoff_time_s) * spec.fps,
                                     std::abs(m.landing_time_s - truth.landing_time_s) * spec.fps});
    ASSERT_LT((m.takeoff_velocity_mps - truth.takeoff_velocity_mps).norm(), 2e-3) << trial;
    ASSERT_NEAR(m.takeoff_angle_rad * kRadToDeg, angle * kRadToDeg, 0.1) << trial;
    ASSERT_NEAR(m.height_m, truth.height_m, 1e-3) << trial;
    ASSERT_NEAR(m.distance_m, truth.distance_m, legs_move ? 0.01 : 1e-3) << trial;
    ASSERT_NEAR(m.landing_com_in_world.z(), truth.landing_com_height_m, legs_move ? 0.005 : 1e-3)
        << trial;
  }
  std::printf("worst instant error without noise: %.4f frames\n", worst_instant_frames);
}

TEST(MeasureJumps, StaysWithinToleranceWithNoise) {
  for (const double noise_m : {0.005, 0.01}) {
    double worst_instant_frames = 0.0, worst_speed = 0.0, worst_angle_deg = 0.0, worst_height = 0.0,
           worst_distance = 0.0;
    for (unsigned seed = 1; seed <= 20; ++seed) {
      SyntheticSeriesSpec spec;
      spec.noise_m = noise_m;
      spec.seed = seed;
      spec.jumps[0].stand_before_s = 0.5 + 0.013 * seed;
      const auto synthetic = MakeSyntheticSeries(spec);
      const JumpAnalysis analysis = Analyze(synthetic.series);
      ASSERT_EQ(analysis.jumps.size(), 1u) << "seed " << seed << ": " << analysis.message;
      const JumpMetrics& m = analysis.jumps[0];
      const auto& truth = synthetic.truth[0];
      worst_instant_frames = std::max(
          {worst_instant_frames, std::abs(m.takeoff_time_s - truth.takeoff_time_s) * spec.fps,
           std::abs(m.landing_time_s - truth.landing_time_s) * spec.fps});
      worst_speed =
          std::max(worst_speed, (m.takeoff_velocity_mps - truth.takeoff_velocity_mps).norm());
      worst_angle_deg =
          std::max(worst_angle_deg,
                   std::abs(m.takeoff_angle_rad - AngleOf(truth.takeoff_velocity_mps)) * kRadToDeg);
      worst_height = std::max(worst_height, std::abs(m.height_m - truth.height_m));
      worst_distance = std::max(worst_distance, std::abs(m.distance_m - truth.distance_m));
      ASSERT_LE(std::abs(m.takeoff_frame - truth.takeoff_frame), 1)
          << "seed " << seed << " noise " << noise_m << ": take-off "
          << (m.takeoff_time_s - truth.takeoff_time_s) * spec.fps << " frames off, landing "
          << (m.landing_time_s - truth.landing_time_s) * spec.fps << " methods " << static_cast<int>(m.takeoff_method) << static_cast<int>(m.landing_method);
      ASSERT_LE(std::abs(m.landing_frame - truth.landing_frame), 1)
          << "seed " << seed << " noise " << noise_m << ": take-off "
          << (m.takeoff_time_s - truth.takeoff_time_s) * spec.fps << " frames off, landing "
          << (m.landing_time_s - truth.landing_time_s) * spec.fps << " methods " << static_cast<int>(m.takeoff_method) << static_cast<int>(m.landing_method);
    }
    // Stated tolerances (docs/biomechanics.md) at 60 fps.
    const double scale = noise_m / 0.01;
    EXPECT_LT(worst_instant_frames, 0.5) << "noise " << noise_m;
    EXPECT_LT(worst_speed, 0.15 * scale + 0.02) << "noise " << noise_m;
    EXPECT_LT(worst_angle_deg, 2.0 * scale + 0.2) << "noise " << noise_m;
    EXPECT_LT(worst_height, 0.02 * scale + 0.002) << "noise " << noise_m;
    EXPECT_LT(worst_distance, 0.03 * scale + 0.003) << "noise " << noise_m;
    std::printf(
        "noise %.3f m: worst instant %.3f frames, speed %.4f m/s, angle %.3f deg, "
        "height %.4f m, distance %.4f m\n",
        noise_m, worst_instant_frames, worst_speed, worst_angle_deg, worst_height, worst_distance);
  }
}

TEST(MeasureJumps, TwoJumpsGiveTwoEntries) {
  SyntheticSeriesSpec spec;
  SyntheticJumpSpec second;
  second.takeoff_velocity_mps = Eigen::Vector3d(-0.5, 1.2, 3.2);
  spec.jumps.push_back(second);
  const auto synthetic = MakeSyntheticSeries(spec);
  const JumpAnalysis analysis = Analyze(synthetic.series);
  ASSERT_EQ(analysis.jumps.size(), 2u) << analysis.message;
  for (int j = 0; j < 2; ++j) {
    EXPECT_EQ(analysis.jumps[j].takeoff_frame, synthetic.truth[j].takeoff_frame);
    EXPECT_EQ(analysis.jumps[j].landing_frame, synthetic.truth[j].landing_frame);
    EXPECT_LT(
        (analysis.jumps[j].takeoff_velocity_mps - synthetic.truth[j].takeoff_velocity_mps).norm(),
        1e-3);
  }
  EXPECT_LT(analysis.jumps[0].end_frame, analysis.jumps[1].start_frame);
}

TEST(MeasureJumps, FlagsAndSkipsLostFramesInFlight) {
  const auto synthetic = MakeSyntheticSeries({});
  BodySeries series = synthetic.series;
  const auto& truth = synthetic.truth[0];
  const int mid = (truth.takeoff_frame + truth.landing_frame) / 2;
  for (int f = mid - 3; f <= mid + 2; ++f) testing::LoseFrame(&series, f);
  const JumpAnalysis analysis = Analyze(series);
  ASSERT_EQ(analysis.jumps.size(), 1u) << analysis.message;
  const JumpMetrics& m = analysis.jumps[0];
  EXPECT_TRUE(m.rests_on_lost_frames);
  EXPECT_EQ(m.num_lost_flight_frames, 6);
  EXPECT_EQ(m.takeoff_frame, truth.takeoff_frame);
  EXPECT_EQ(m.landing_frame, truth.landing_frame);
  EXPECT_LT((m.takeoff_velocity_mps - truth.takeoff_velocity_mps).norm(), 1e-3);
  EXPECT_NEAR(m.height_m, truth.height_m, 1e-3);
  for (int f = mid - 3; f <= mid + 2; ++f) {
    EXPECT_EQ(analysis.phases.phases[f], Phase::kOther) << f;
  }
}

TEST(MeasureJumps, ANoisyFrameIsNotAJump) {
  // One frame with the feet 10 cm up while standing still.
  auto synthetic = MakeSyntheticSeries({});
  BodySeries& series = synthetic.series;
  for (const int k : {3, 4, 7, 8}) series.samples[10].keypoints_in_world[k].z() += 0.10;
  const JumpAnalysis analysis = Analyze(series);
  ASSERT_EQ(analysis.jumps.size(), 1u);
  EXPECT_EQ(analysis.jumps[0].takeoff_frame, synthetic.truth[0].takeoff_frame);
}

TEST(MeasureJumps, MeasuresABackwardSomersault) {
  for (const bool provided : {false, true}) {
    SyntheticSeriesSpec spec;
    spec.provide_orientation = provided;
    spec.noise_m = 0.005;
    spec.jumps[0].takeoff_velocity_mps = Eigen::Vector3d(-0.3, 0.2, 4.2);
    spec.jumps[0].push_s = 0.3;
    spec.jumps[0].somersault_rad = 2 * std::numbers::pi;
    const auto synthetic = MakeSyntheticSeries(spec);
    const JumpAnalysis analysis = Analyze(synthetic.series);
    ASSERT_EQ(analysis.jumps.size(), 1u) << analysis.message;
    EXPECT_NEAR(analysis.jumps[0].somersault_rad * kRadToDeg, 360.0, 5.0);
    EXPECT_NEAR(analysis.jumps[0].twist_rad * kRadToDeg, 0.0, 5.0);
  }
  SyntheticSeriesSpec forward;
  forward.jumps[0].takeoff_velocity_mps = Eigen::Vector3d(0.5, 0.0, 4.2);
  forward.jumps[0].push_s = 0.3;
  forward.jumps[0].somersault_rad = -2 * std::numbers::pi;
  const JumpAnalysis analysis = Analyze(MakeSyntheticSeries(forward).series);
  ASSERT_EQ(analysis.jumps.size(), 1u);
  EXPECT_NEAR(analysis.jumps[0].somersault_rad * kRadToDeg, -360.0, 5.0);
}

TEST(MeasureJumps, MeasuresTwistsWithTheirSign) {
  for (const double sign : {1.0, -1.0}) {
    SyntheticSeriesSpec spec;
    spec.noise_m = 0.005;
    spec.jumps[0].takeoff_velocity_mps = Eigen::Vector3d(0.0, 0.0, 3.5);
    spec.jumps[0].twist_rad = sign * 2 * std::numbers::pi;
    const JumpAnalysis analysis = Analyze(MakeSyntheticSeries(spec).series);
    ASSERT_EQ(analysis.jumps.size(), 1u);
    EXPECT_NEAR(analysis.jumps[0].twist_rad * kRadToDeg, sign * 360.0, 5.0);
    EXPECT_NEAR(analysis.jumps[0].somersault_rad * kRadToDeg, 0.0, 5.0);
  }
}

TEST(MeasureJumps, SeparatesSomersaultAndTwistOfATwistingSalto) {
  SyntheticSeriesSpec spec;
  spec.provide_orientation = true;
  spec.jumps[0].takeoff_velocity_mps = Eigen::Vector3d(0.0, -0.3, 4.5);
  spec.jumps[0].push_s = 0.3;
  spec.jumps[0].somersault_rad = 2 * std::numbers::pi;
  spec.jumps[0].twist_rad = 2 * std::numbers::pi;
  const JumpAnalysis analysis = Analyze(MakeSyntheticSeries(spec).series);
  ASSERT_EQ(analysis.jumps.size(), 1u);
  EXPECT_NEAR(analysis.jumps[0].somersault_rad * kRadToDeg, 360.0, 5.0);
  EXPECT_NEAR(analysis.jumps[0].twist_rad * kRadToDeg, 360.0, 5.0);
}

TEST(MeasureJumps, MeasuresTheSplitOfASplitLeap) {
  SyntheticSeriesSpec spec;
  spec.fps = 120.0;
  spec.jumps[0].split_rad = 170.0 / kRadToDeg;
  const JumpAnalysis analysis = Analyze(MakeSyntheticSeries(spec).series);
  ASSERT_EQ(analysis.jumps.size(), 1u);
  EXPECT_NEAR(analysis.jumps[0].max_split_rad * kRadToDeg, 170.0, 1.0);
}

TEST(MeasureJumps, RejectsBadOptions) {
  JumpMetricsOptions options;
  options.min_flight_frames = 1;
  EXPECT_THROW(options.Check(), InvalidOptions);
  options = {};
  options.liftoff_min_clearance_m = 0.0;
  EXPECT_THROW(options.Check(), InvalidOptions);
  const BodySeries empty;
  EXPECT_THROW(MeasureJumps(MakeSyntheticSeries({}).series, FootContactSeries{}, {}),
               InvalidOptions);
  EXPECT_NO_THROW(AnalyzeJumps(empty, {}));
}

}  // namespace
}  // namespace takeoff

namespace takeoff {
namespace {

TEST(MeasureJumps, AClipWithoutFlightGivesNoJump) {
  // Stand, crouch and push up to just before take-off, then the same frames
  // backwards: a squat whose feet never leave the floor.
  const auto synthetic = MakeSyntheticSeries({});
  const int last = synthetic.truth[0].takeoff_frame - 2;
  BodySeries series;
  series.fps = synthetic.series.fps;
  for (int f = 0; f <= last; ++f) series.samples.push_back(synthetic.series.samples[f]);
  for (int f = last - 1; f >= 0; --f) series.samples.push_back(synthetic.series.samples[f]);
  for (int k = 0; k < series.size(); ++k) series.samples[k].time_s = k / series.fps;
  const JumpAnalysis analysis = Analyze(series);
  EXPECT_TRUE(analysis.success);
  EXPECT_TRUE(analysis.jumps.empty()) << analysis.message;
  for (const Phase phase : analysis.phases.phases) EXPECT_NE(phase, Phase::kFlight);
}

// A flic-flac in miniature: take-off, a first ballistic arc, 0.15 s on the
// hands (wrists planted 15 cm up, the COM still), a second arc with another
// velocity, landing. Feet rise with a smoothstep after take-off and are back
// in their standing offset before touch-down, so both instants are kinks.
TEST(MeasureJumps, HandSupportSplitsTheFlightIntoTwoArcsOfOneJump) {
  constexpr double kFps = 60.0;
  const auto tmpl = testing::StandingTemplate();
  const double t0 = 0.5, arc1 = 0.35, support = 0.15;
  const Eigen::Vector3d v1(0.5, 0.0, 3.0), v2(-0.8, 0.0, 2.2);
  const Eigen::Vector3d com0(0.0, 3.0, 1.0);
  const Eigen::Vector3d com1 = com0 + v1 * arc1 - Eigen::Vector3d(0, 0, 0.5 * testing::kG * arc1 * arc1);
  const double t1 = t0 + arc1, t2 = t1 + support;
  // Second arc lands when its COM is back at 1.0 m.
  const double dz = com1.z() - com0.z();
  const double arc2 = (v2.z() + std::sqrt(v2.z() * v2.z() + 2 * testing::kG * dz)) / testing::kG;
  const double t3 = t2 + arc2;
  const Eigen::Vector3d com3 =
      com1 + v2 * arc2 - Eigen::Vector3d(0, 0, 0.5 * testing::kG * arc2 * arc2);
  const Eigen::Vector2d hands_xy = com1.head<2>() + Eigen::Vector2d(0.2, 0.0);
  auto smooth = [](double u) {
    u = std::clamp(u, 0.0, 1.0);
    return u * u * (3 - 2 * u);
  };
  BodySeries series;
  series.fps = kFps;
  const int frames = static_cast<int>((t3 + 0.6) * kFps);
  for (int k = 0; k < frames; ++k) {
    const double t = k / kFps;
    BodySample s;
    s.time_s = t;
    s.valid = true;
    Eigen::Vector3d com = t < t0 ? com0 : com3;
    double lift = 0.0;  // feet drawn up in the air
    bool on_hands = false;
    if (t >= t0 && t < t1) {
      const double tau = t - t0;
      com = com0 + v1 * tau - Eigen::Vector3d(0, 0, 0.5 * testing::kG * tau * tau);
      lift = 0.4 * smooth(tau / 0.15);
    } else if (t >= t1 && t < t2) {
      com = com1;
      lift = 0.4;
      on_hands = true;
    } else if (t >= t2 && t < t3) {
      const double tau = t - t2;
      com = com1 + v2 * tau - Eigen::Vector3d(0, 0, 0.5 * testing::kG * tau * tau);
      lift = 0.4 * (1.0 - smooth((tau - (arc2 - 0.2)) / 0.1));
    }
    for (int i = 0; i < kNumKeypoints; ++i) {
      s.keypoints_in_world[i] = com + tmpl[i];
      if (testing::IsFoot(i)) s.keypoints_in_world[i].z() += lift;
    }
    if (on_hands) {
      for (const Keypoint w : {Keypoint::kLeftWrist, Keypoint::kRightWrist}) {
        const double side = w == Keypoint::kLeftWrist ? 0.2 : -0.2;
        s.keypoints_in_world[static_cast<int>(w)] =
            Eigen::Vector3d(hands_xy.x(), hands_xy.y() + side, 0.15);
      }
    }
    s.com_in_world = com;
    series.samples.push_back(s);
  }
  const JumpAnalysis analysis = Analyze(series);
  ASSERT_EQ(analysis.jumps.size(), 1u) << analysis.message;
  const JumpMetrics& m = analysis.jumps[0];
  ASSERT_EQ(m.hand_supports.size(), 1u);
  EXPECT_NEAR(m.takeoff_time_s, t0, 0.05 / kFps);
  EXPECT_NEAR(m.landing_time_s, t3, 0.05 / kFps);
  EXPECT_LT((m.takeoff_velocity_mps - v1).norm(), 1e-3);
  EXPECT_NEAR(m.height_m, v1.z() * v1.z() / (2 * testing::kG), 1e-3);
  EXPECT_NEAR(m.distance_m, (com3 - com0).head<2>().norm(), 1e-3);
  // The wrists jump to and from the floor here (no motion to find a kink
  // in), so the hand instants are known to a frame: between the last frame
  // of one state and the first of the next.
  EXPECT_GE(m.hand_supports[0].down_time_s, t1 - 1.0 / kFps - 1e-9);
  EXPECT_LE(m.hand_supports[0].down_time_s, t1 + 1.0 / kFps + 1e-9);
  EXPECT_GE(m.hand_supports[0].up_time_s, t2 - 1.0 / kFps - 1e-9);
  EXPECT_LE(m.hand_supports[0].up_time_s, t2 + 1e-9);
  for (int k = 0; k < series.size(); ++k) {
    const double t = k / kFps;
    if (t > t1 + 1.0 / kFps && t < t2 - 1.0 / kFps) {
      EXPECT_EQ(analysis.phases.phases[k], Phase::kOther) << k;
    }
    if ((t > t0 + 1.0 / kFps && t < t1 - 1.0 / kFps) ||
        (t > t2 + 1.0 / kFps && t < t3 - 1.0 / kFps)) {
      EXPECT_EQ(analysis.phases.phases[k], Phase::kFlight) << k;
    }
  }
}

TEST(MeasureJumps, NoisyFeetThatMissTheLandingAreOverruledByTheCom) {
  // Noisy poses (5 mm) whose feet stay 8 cm up for 8 frames after touch-down
  // (a tracker's feet that do not come down): the contact is seen 8 frames
  // late, but the COM stops falling freely at the landing.
  SyntheticSeriesSpec spec;
  spec.noise_m = 0.005;
  auto synthetic = MakeSyntheticSeries(spec);
  BodySeries& series = synthetic.series;
  const auto& truth = synthetic.truth[0];
  for (int f = truth.landing_frame; f < truth.landing_frame + 8; ++f) {
    for (const int k : {3, 4, 7, 8}) series.samples[f].keypoints_in_world[k].z() += 0.08;
  }
  const JumpAnalysis analysis = Analyze(series);
  ASSERT_EQ(analysis.jumps.size(), 1u) << analysis.message;
  const JumpMetrics& m = analysis.jumps[0];
  const double frame_s = 1.0 / series.fps;
  EXPECT_EQ(m.landing_method, InstantMethod::kComDeparture);
  // The support shows once it lifts the COM 3 σ above free fall on two
  // frames: at 60 fps and σ = 5 mm that is 2-3 frames after touch-down
  // (8 frames without the COM's check).
  EXPECT_NEAR(m.landing_time_s, truth.landing_time_s, 3.0 * frame_s);
  EXPECT_NEAR(m.height_m, truth.height_m, 0.02);
  EXPECT_TRUE(m.low_confidence);
}

}  // namespace
}  // namespace takeoff

namespace takeoff {
namespace {

TEST(MeasureJumps, AFootLiftWhileTheComStaysSupportedIsNoJump) {
  // Tracked-like noise (5 mm); while standing, both feet of the poses lift
  // 12 cm for 2 frames (a blip) and later for 16 frames (0.27 s, a phantom
  // flight a tracker's feet can show in a run-up), but the COM stays on the
  // floor. The real jump after them is the only one.
  for (unsigned seed = 1; seed <= 10; ++seed) {
    SyntheticSeriesSpec spec;
    spec.noise_m = 0.005;
    spec.seed = seed;
    spec.jumps[0].stand_before_s = 1.2;
    auto synthetic = MakeSyntheticSeries(spec);
    BodySeries& series = synthetic.series;
    for (const auto& [first, count] : {std::pair{6, 2}, std::pair{30, 16}}) {
      for (int f = first; f < first + count; ++f) {
        for (const int k : {3, 4, 7, 8}) series.samples[f].keypoints_in_world[k].z() += 0.12;
      }
    }
    const JumpAnalysis analysis = Analyze(series);
    ASSERT_EQ(analysis.jumps.size(), 1u) << "seed " << seed << ": " << analysis.message;
    EXPECT_NEAR(analysis.jumps[0].takeoff_time_s, synthetic.truth[0].takeoff_time_s,
                1.0 / spec.fps)
        << "seed " << seed;
  }
}

TEST(MeasureJumps, RobustFitOfNoisyPosesIgnoresOutlierFrames) {
  // Noisy poses (5 mm) with three frames in the air whose COM a tracker put
  // 25 cm off (mostly in depth): the take-off velocity and height stay
  // within the tolerances of clean noisy poses.
  double worst_speed = 0.0, worst_height = 0.0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    SyntheticSeriesSpec spec;
    spec.noise_m = 0.005;
    spec.seed = seed;
    auto synthetic = MakeSyntheticSeries(spec);
    BodySeries& series = synthetic.series;
    const auto& truth = synthetic.truth[0];
    const int middle = (truth.takeoff_frame + truth.landing_frame) / 2;
    for (const int f : {middle + 2, middle + 3, middle + 4}) {
      series.samples[f].com_in_world += Eigen::Vector3d(0.05, 0.25, -0.10);
    }
    const JumpAnalysis analysis = Analyze(series);
    ASSERT_EQ(analysis.jumps.size(), 1u) << "seed " << seed << ": " << analysis.message;
    const JumpMetrics& m = analysis.jumps[0];
    worst_speed = std::max(worst_speed, (m.takeoff_velocity_mps - truth.takeoff_velocity_mps).norm());
    worst_height = std::max(worst_height, std::abs(m.height_m - truth.height_m));
  }
  std::printf("COM outliers in flight: worst velocity error %.3f m/s, height %.4f m\n",
              worst_speed, worst_height);
  EXPECT_LT(worst_speed, 0.1);
  EXPECT_LT(worst_height, 0.015);
}

TEST(MeasureJumps, OneFrameOfAThrownKneeIsNotTheSplitOfNoisyPoses) {
  // Noisy poses (5 mm) of a jump with the legs together; on one frame in the
  // air the tracker throws the left knee 0.4 m forward (a 70° split for that
  // frame alone). Legs cannot open and close within a frame: the split stays
  // that of the legs together. With a real split (100°) held over the middle
  // of the flight, the split is found.
  for (const double split_deg : {0.0, 100.0}) {
    SyntheticSeriesSpec spec;
    spec.noise_m = 0.005;
    spec.jumps[0].split_rad = split_deg / kRadToDeg;
    auto synthetic = MakeSyntheticSeries(spec);
    BodySeries& series = synthetic.series;
    const auto& truth = synthetic.truth[0];
    const int spike = truth.takeoff_frame + 5;
    series.samples[spike].keypoints_in_world[2] += Eigen::Vector3d(0.4, 0.0, 0.3);
    const JumpAnalysis analysis = Analyze(series);
    ASSERT_EQ(analysis.jumps.size(), 1u) << analysis.message;
    EXPECT_NEAR(analysis.jumps[0].max_split_rad * kRadToDeg, split_deg, 5.0) << split_deg;
  }
}

}  // namespace
}  // namespace takeoff
