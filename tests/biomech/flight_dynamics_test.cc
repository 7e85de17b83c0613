#include "takeoff/biomech/flight_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "takeoff/biomech/analysis.h"
#include "takeoff/biomech/jump_metrics.h"
#include "takeoff/biomech/rotation.h"
#include "takeoff/biomech/what_if.h"
#include "tests/biomech/synthetic_jump.h"

namespace takeoff {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadToDeg = 180.0 / kPi;

// A body in the air whose shape is a base pose scaled by s(t) about the
// pelvis: every mass element moves along its ray from the COM, so the shape
// change carries no angular momentum and L = I(t)·φ'(t) for any mass
// distribution, with I(t) = s(t)² I(0). Constant L therefore means
// φ'(t) = φ'(0) / s(t)²: the truth needs no inertia at all. The body turns
// backward about the world y axis (the athlete faces +x, left = +y).
struct ScaledFlight {
  double fps = 30.0;
  double takeoff_s = 0.0123;  // sub-frame instants
  double landing_s = 0.9171;
  double rate0_radps = 6.0;   // φ' at s = 1
  double tuck = 0.4;          // s dips to 1 − tuck mid-flight (I to 36 %)

  double Scale(double t) const {
    const double u = (t - takeoff_s) / (landing_s - takeoff_s);
    return 1.0 - 0.5 * tuck * (1.0 - std::cos(2.0 * kPi * u));
  }
  // φ(t) − φ(takeoff): Simpson's rule on φ' = rate0 / s², 20 000 steps.
  double Angle(double t) const {
    const int n = 20000;
    const double h = (t - takeoff_s) / n;
    double sum = 0.0;
    for (int i = 0; i <= n; ++i) {
      const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      const double s = Scale(takeoff_s + i * h);
      sum += w * rate0_radps / (s * s);
    }
    return sum * h / 3.0;
  }
};

// The standing template posed as a pike: legs forward, arms forward.
std::array<Eigen::Vector3d, kNumKeypoints> BasePose() {
  std::array<Eigen::Vector3d, kNumKeypoints> k = testing::StandingTemplate();
  const Eigen::Vector3d pelvis = k[static_cast<int>(Keypoint::kPelvis)];
  for (Eigen::Vector3d& p : k) p -= pelvis;
  // Legs rotated 100° forward about the hip line, arms 60°.
  const Eigen::AngleAxisd legs(-100.0 / kRadToDeg, Eigen::Vector3d::UnitY());
  const Eigen::AngleAxisd arms(-60.0 / kRadToDeg, Eigen::Vector3d::UnitY());
  for (const int i : {2, 3, 4, 6, 7, 8}) {
    const int hip = i < 5 ? 1 : 5;
    k[i] = k[hip] + legs * (k[i] - k[hip]);
  }
  for (const int i : {12, 13, 15, 16}) {
    const int shoulder = i < 14 ? 11 : 14;
    k[i] = k[shoulder] + arms * (k[i] - k[shoulder]);
  }
  return k;
}

BodySeries MakeScaledFlight(const ScaledFlight& flight, int* takeoff_frame, int* landing_frame) {
  const auto base = BasePose();
  BodySeries series;
  series.fps = flight.fps;
  const int frames = static_cast<int>(std::ceil(flight.landing_s * flight.fps)) + 1;
  for (int f = 0; f <= frames; ++f) {
    BodySample s;
    s.time_s = f / flight.fps;
    s.valid = true;
    const double t = s.time_s;
    const double scale = flight.Scale(t);
    // Backward = about the athlete's right = −y.
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(-flight.Angle(t), Eigen::Vector3d::UnitY()).toRotationMatrix();
    const double dt = t - flight.takeoff_s;
    const Eigen::Vector3d pelvis(0.5 * dt, 4.0, 1.0 + 3.5 * dt - 0.5 * 9.81 * dt * dt);
    for (int k = 0; k < kNumKeypoints; ++k) {
      s.keypoints_in_world[k] = pelvis + turn * (scale * base[k]);
    }
    s.com_in_world = pelvis;
    series.samples.push_back(s);
  }
  *takeoff_frame = static_cast<int>(std::floor(flight.takeoff_s * flight.fps));
  *landing_frame = static_cast<int>(std::ceil(flight.landing_s * flight.fps));
  return series;
}

TEST(FlightDynamics, ConstantAngularMomentumTuckingThenOpeningMatchesTheIntegral) {
  const ScaledFlight flight;
  int takeoff_frame = 0, landing_frame = 0;
  const BodySeries series = MakeScaledFlight(flight, &takeoff_frame, &landing_frame);
  JumpMetrics jump;
  jump.takeoff_frame = takeoff_frame;
  jump.landing_frame = landing_frame;
  jump.takeoff_time_s = flight.takeoff_s;
  jump.landing_time_s = flight.landing_s;
  const KeypointMassModel model(BodyInertiaOptions{});
  const FlightDynamics d = AnalyzeFlightDynamics(series, jump, model);
  ASSERT_TRUE(d.valid);
  const double truth = flight.Angle(flight.landing_s);
  EXPECT_GT(truth * kRadToDeg, 500.0);  // a real test: well over one turn
  EXPECT_NEAR(d.predicted_somersault_rad * kRadToDeg, truth * kRadToDeg, 1.0);
  std::printf("constant-L tuck-and-open flight: truth %.3f°, predicted %.3f°\n", truth * kRadToDeg,
              d.predicted_somersault_rad * kRadToDeg);
  // L is the same from every pair: the spread is a small part of it.
  EXPECT_GT(d.somersault_angular_momentum, 0.0);
  EXPECT_LT(d.angular_momentum_spread, 0.01 * d.somersault_angular_momentum);
  // The axis is the body's left, horizontal.
  EXPECT_NEAR(d.somersault_axis.y(), 1.0, 1e-9);
  // The orientation-based somersault agrees with the integral.
  const FlightRotation measured =
      MeasureFlightRotation(series, takeoff_frame + 1, landing_frame - 1, flight.takeoff_s,
                            flight.landing_s);
  EXPECT_NEAR(measured.somersault_rad * kRadToDeg, truth * kRadToDeg, 1.0);
}

TEST(FlightDynamics, RigidTurnGivesInertiaTimesRateExactly) {
  // One frame apart, a rigid body turned by 0.5 rad: L = I ω with ω = 0.5 / dt.
  BodySample a, b;
  a.valid = b.valid = true;
  b.time_s = 1.0 / 30.0;
  const auto base = BasePose();
  const Eigen::AngleAxisd turn(0.5, Eigen::Vector3d(0.2, 1.0, -0.1).normalized());
  for (int k = 0; k < kNumKeypoints; ++k) {
    a.keypoints_in_world[k] = base[k];
    b.keypoints_in_world[k] = turn * base[k] + Eigen::Vector3d(0.1, 0.0, 0.05);
  }
  const KeypointMassModel model(BodyInertiaOptions{.mass_kg = 70.0});
  const std::optional<Eigen::Vector3d> l = model.AngularMomentum(a, b);
  ASSERT_TRUE(l.has_value());
  // The inertia half way: a turned by half the angle.
  BodySample mid = a;
  const Eigen::AngleAxisd half(0.25, turn.axis());
  for (int k = 0; k < kNumKeypoints; ++k) mid.keypoints_in_world[k] = half * base[k];
  const Eigen::Vector3d expected =
      model.Inertia(mid).inertia_about_com * turn.axis() * (0.5 / b.time_s);
  EXPECT_LT((*l - expected).norm(), 1e-9 * expected.norm()) << l->transpose() << " vs " << expected.transpose();
}

TEST(FlightDynamics, StandardShapesOrderByInertia) {
  BodySample like;
  like.valid = true;
  like.keypoints_in_world = testing::StandingTemplate();
  const SegmentLengths lengths = SegmentLengthsOf(like);
  const KeypointMassModel model(BodyInertiaOptions{});
  double inertia[kNumFlightShapes];
  for (int k = 0; k < kNumFlightShapes; ++k) {
    const BodyInertia body = model.Inertia(FlightShapePose(static_cast<FlightShape>(k), lengths));
    ASSERT_TRUE(body.valid);
    inertia[k] = body.MomentAbout(Eigen::Vector3d::UnitY());
  }
  const double tuck = inertia[static_cast<int>(FlightShape::kTuck)];
  const double pike = inertia[static_cast<int>(FlightShape::kPike)];
  const double layout = inertia[static_cast<int>(FlightShape::kLayout)];
  EXPECT_LT(tuck, pike);
  EXPECT_LT(pike, layout);
  // A layout's somersault inertia is roughly 2.5-4 times a tuck's (Yeadon's
  // figures for gymnasts); this model's lies in that range.
  EXPECT_GT(layout / tuck, 2.0);
  EXPECT_LT(layout / tuck, 5.0);
}

TEST(FlightDynamics, IntegratesThePiecewiseLinearInterpolant) {
  const std::vector<double> t = {1.0, 2.0, 4.0};
  const std::vector<double> v = {1.0, 3.0, 3.0};
  // Held at 1 over [0.5, 1], ramp 1→3 over [1, 2], 3 over [2, 4.5].
  EXPECT_NEAR(IntegratePiecewiseLinear(t, v, 0.5, 4.5), 0.5 + 2.0 + 7.5, 1e-12);
  EXPECT_NEAR(IntegratePiecewiseLinear(t, v, 1.5, 1.75), 0.25 * 2.25, 1e-12);
  EXPECT_EQ(IntegratePiecewiseLinear({}, {}, 0.0, 1.0), 0.0);
}

TEST(WhatIfRotation, SomersaultScalesWithFlightTimeAndNamesTheNextHalfTurn) {
  TakeoffConditions c;
  c.speed_mps = 4.0;
  c.angle_rad = 70.0 / kRadToDeg;
  c.takeoff_height_m = c.landing_height_m = 1.0;
  c.rotation_known = true;
  c.somersault_angular_momentum = 40.0;  // kg m²/s
  c.mean_inverse_inertia = 1.0 / 5.0;    // 8 rad/s
  c.shape_inertia = {3.5, 5.0, 12.0};    // tuck, pike, layout
  const WhatIfAnalysis w = AnalyzeWhatIf(c, JumpGoal::kRotationTime, {});
  const double time = w.measured_outcome.flight_time_s;
  EXPECT_NEAR(w.predicted_somersault_rad, 8.0 * time, 1e-9);
  for (const FlightOutcome& row : w.same_speed) {
    EXPECT_NEAR(row.somersault_rad, 8.0 * row.flight_time_s, 1e-9);
  }
  EXPECT_NEAR(w.shape_somersault_rad[0], 40.0 / 3.5 * time, 1e-9);
  ASSERT_TRUE(w.next_half_turn.valid);
  const double turned = 8.0 * time;  // 0.76 s: 6.1 rad = 349°
  EXPECT_NEAR(w.next_half_turn.target_rad, kPi * (std::floor(turned / kPi) + 1), 1e-12);
  EXPECT_NEAR(w.next_half_turn.flight_time_s * 8.0, w.next_half_turn.target_rad, 1e-9);
  ASSERT_TRUE(w.next_half_turn.angle_rad.has_value());
  EXPECT_NEAR(PredictFlight(4.0, *w.next_half_turn.angle_rad, 1.0, 1.0).flight_time_s,
              w.next_half_turn.flight_time_s, 1e-6);
  ASSERT_TRUE(w.next_half_turn.speed_mps.has_value());
  EXPECT_NEAR(PredictFlight(*w.next_half_turn.speed_mps, c.angle_rad, 1.0, 1.0).flight_time_s,
              w.next_half_turn.flight_time_s, 1e-9);
  EXPECT_NEAR(w.next_half_turn.angular_momentum * time * c.mean_inverse_inertia,
              w.next_half_turn.target_rad, 1e-9);
  EXPECT_NE(w.advice.find("angular momentum"), std::string::npos) << w.advice;
  EXPECT_EQ(w.advice.back(), '.');
  // Without rotation nothing turns.
  c.rotation_known = false;
  const WhatIfAnalysis still = AnalyzeWhatIf(c, JumpGoal::kRotationTime, {});
  EXPECT_EQ(still.predicted_somersault_rad, 0.0);
  EXPECT_FALSE(still.next_half_turn.valid);
}

TEST(HonestNumbers, CleanJumpIsNotFlagged) {
  const auto synthetic = testing::MakeSyntheticSeries({});
  const JumpAnalysis analysis = AnalyzeJumps(synthetic.series, {});
  ASSERT_EQ(analysis.jumps.size(), 1u);
  EXPECT_FALSE(analysis.jumps[0].low_confidence);
  EXPECT_TRUE(analysis.jumps[0].low_confidence_frames.empty());
  EXPECT_TRUE(analysis.jumps[0].low_confidence_reasons.empty());
}

TEST(HonestNumbers, LostAndUnsureFramesFlagTheJump) {
  const auto synthetic = testing::MakeSyntheticSeries({});
  BodySeries series = synthetic.series;
  const auto& truth = synthetic.truth[0];
  const int mid = (truth.takeoff_frame + truth.landing_frame) / 2;
  testing::LoseFrame(&series, mid);
  series.samples[mid + 3].confidence = 0.2;
  series.samples[mid - 4].confidence = 0.4;
  series.samples[mid - 5].confidence = 0.9;  // above the floor: not flagged
  const JumpAnalysis analysis = AnalyzeJumps(series, {});
  ASSERT_EQ(analysis.jumps.size(), 1u);
  const JumpMetrics& m = analysis.jumps[0];
  EXPECT_TRUE(m.low_confidence);
  EXPECT_EQ(m.low_confidence_frames, (std::vector<int>{mid - 4, mid, mid + 3}));
  ASSERT_EQ(m.low_confidence_reasons.size(), 2u);
  EXPECT_NE(m.low_confidence_reasons[0].find("1 lost frame"), std::string::npos);
  EXPECT_NE(m.low_confidence_reasons[1].find("2 frame(s) with tracking confidence"),
            std::string::npos);
}

TEST(HonestNumbers, ComOffTheParabolaFlagsTheJump) {
  auto synthetic = testing::MakeSyntheticSeries({});
  BodySeries& series = synthetic.series;
  const auto& truth = synthetic.truth[0];
  // A COM that wobbles ±6 cm in flight (a tracker's COM noise).
  for (int f = truth.takeoff_frame + 1; f < truth.landing_frame; ++f) {
    series.samples[f].com_in_world.x() += (f % 2 == 0 ? 0.06 : -0.06);
  }
  const JumpAnalysis analysis = AnalyzeJumps(series, {});
  ASSERT_EQ(analysis.jumps.size(), 1u);
  const JumpMetrics& m = analysis.jumps[0];
  EXPECT_TRUE(m.low_confidence);
  bool found = false;
  for (const std::string& r : m.low_confidence_reasons) found |= r.find("ballistic fit") != std::string::npos;
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace takeoff
