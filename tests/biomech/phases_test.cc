#include "takeoff/biomech/phases.h"

#include <gtest/gtest.h>

#include "takeoff/biomech/analysis.h"
#include "takeoff/core/error.h"
#include "tests/biomech/synthetic_jump.h"

namespace takeoff {
namespace {

TEST(LabelPhases, FollowsStandCrouchTakeoffFlightLandingStand) {
  for (const double noise_m : {0.0, 0.01}) {
    testing::SyntheticSeriesSpec spec;
    spec.noise_m = noise_m;
    const auto synthetic = testing::MakeSyntheticSeries(spec);
    const JumpAnalysis analysis = AnalyzeJumps(synthetic.series, {});
    ASSERT_EQ(analysis.jumps.size(), 1u);
    const JumpMetrics& jump = analysis.jumps[0];
    const auto& truth = synthetic.truth[0];
    const std::vector<Phase>& phases = analysis.phases.phases;
    const double fps = spec.fps;
    EXPECT_NEAR(analysis.phases.standing_com_height_m, spec.standing_com_m, 0.01);
    // The phases come in this order, each at least once, with nothing else between.
    const std::vector<Phase> expected = {Phase::kStand,  Phase::kCrouch,  Phase::kTakeoff,
                                         Phase::kFlight, Phase::kLanding, Phase::kStand};
    std::vector<Phase> runs;
    for (const Phase p : phases) {
      if (runs.empty() || runs.back() != p) runs.push_back(p);
    }
    EXPECT_EQ(runs, expected) << "noise " << noise_m;
    for (int f = jump.takeoff_frame + 1; f < jump.landing_frame; ++f) {
      EXPECT_EQ(phases[f], Phase::kFlight);
    }
    EXPECT_EQ(phases[jump.takeoff_frame], Phase::kTakeoff);
    EXPECT_EQ(phases[jump.landing_frame], Phase::kLanding);
    // The crouch begins near the start of the COM's descent and the push
    // near its lowest point.
    EXPECT_NEAR(jump.start_frame / fps, truth.crouch_start_s, 0.15);
    int first_takeoff = 0;
    while (phases[first_takeoff] != Phase::kTakeoff) ++first_takeoff;
    EXPECT_NEAR(first_takeoff / fps, truth.lowest_s, 0.06);
    EXPECT_GT(jump.end_frame, jump.landing_frame);
    EXPECT_LT(jump.end_frame / fps, truth.stand_again_s + 0.1);
  }
}

TEST(LabelPhases, ApproachWhenMovingOnTheFloor) {
  // Walking at 1.2 m/s with the feet on the floor (a gliding approach).
  BodySeries series;
  series.fps = 30.0;
  for (int f = 0; f < 60; ++f) {
    BodySample s;
    s.time_s = f / 30.0;
    s.valid = true;
    s.com_in_world = Eigen::Vector3d(1.2 * s.time_s, 3.0, 1.0);
    for (auto& k : s.keypoints_in_world) k = s.com_in_world;
    for (const Keypoint k : kFootKeypoints) s.keypoints_in_world[static_cast<int>(k)].z() = 0.05;
    series.samples.push_back(s);
  }
  testing::LoseFrame(&series, 30);
  const JumpAnalysis analysis = AnalyzeJumps(series, {});
  EXPECT_TRUE(analysis.jumps.empty());
  for (int f = 0; f < 60; ++f) {
    EXPECT_EQ(analysis.phases.phases[f], f == 30 ? Phase::kOther : Phase::kApproach) << f;
  }
}

TEST(PhaseName, MatchesTheFormatsVocabulary) {
  EXPECT_EQ(PhaseName(Phase::kStand), "stand");
  EXPECT_EQ(PhaseName(Phase::kApproach), "approach");
  EXPECT_EQ(PhaseName(Phase::kCrouch), "crouch");
  EXPECT_EQ(PhaseName(Phase::kTakeoff), "takeoff");
  EXPECT_EQ(PhaseName(Phase::kFlight), "flight");
  EXPECT_EQ(PhaseName(Phase::kLanding), "landing");
  EXPECT_EQ(PhaseName(Phase::kOther), "other");
}

TEST(LabelPhases, RejectsBadOptions) {
  PhaseOptions options;
  options.crouch_depth_m = -1.0;
  EXPECT_THROW(options.Check(), InvalidOptions);
  std::vector<JumpMetrics> jumps;
  EXPECT_THROW(LabelPhases(BodySeries{}, FootContactSeries{}, &jumps, options), InvalidOptions);
}

}  // namespace
}  // namespace takeoff
