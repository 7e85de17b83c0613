#include "takeoff/biomech/what_if.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "takeoff/biomech/analysis.h"
#include "takeoff/core/error.h"
#include "tests/biomech/synthetic_jump.h"

namespace takeoff {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(AnalyzeWhatIf, TheMeasuredAngleReproducesTheMeasuredJump) {
  testing::SyntheticSeriesSpec spec;
  spec.jumps[0].landing_shortening_m = 0.1;
  const JumpAnalysis analysis = AnalyzeJumps(testing::MakeSyntheticSeries(spec).series, {});
  ASSERT_EQ(analysis.jumps.size(), 1u);
  const JumpMetrics& jump = analysis.jumps[0];
  const WhatIfAnalysis what_if = AnalyzeWhatIf(TakeoffConditionsOf(jump), JumpGoal::kHeight, {});
  EXPECT_TRUE(what_if.measured_outcome.lands);
  EXPECT_NEAR(what_if.measured_outcome.height_m, jump.height_m, 1e-9);
  EXPECT_NEAR(what_if.measured_outcome.distance_m, jump.distance_m, 1e-9);
  EXPECT_NEAR(what_if.measured_outcome.flight_time_s, jump.flight_time_s, 1e-9);
  bool found = false;
  for (const FlightOutcome& o : what_if.same_speed) {
    found = found || std::abs(o.angle_rad - jump.takeoff_angle_rad) < 1e-12;
  }
  EXPECT_TRUE(found);
}

TEST(AnalyzeWhatIf, TableCoversZeroToNinetyDegreesAndTheMeasuredAngle) {
  const WhatIfAnalysis w = AnalyzeWhatIf({3.0, 47.3 * kDeg, 1.0, 1.0}, JumpGoal::kDistance, {});
  ASSERT_EQ(w.same_speed.size(), 20u);  // 0, 5, ..., 90 and 47.3
  ASSERT_EQ(w.with_tradeoff.size(), 20u);
  EXPECT_NEAR(w.same_speed.front().angle_rad, 0.0, 1e-12);
  EXPECT_NEAR(w.same_speed.back().angle_rad, 90.0 * kDeg, 1e-12);
  for (size_t i = 1; i < w.same_speed.size(); ++i) {
    EXPECT_LT(w.same_speed[i - 1].angle_rad, w.same_speed[i].angle_rad);
  }
}

TEST(OptimumDistanceAngle, Is45DegreesForEqualHeights) {
  for (const double v : {1.0, 3.0, 8.0}) {
    EXPECT_NEAR(OptimumDistanceAngle(v, 1.0, 1.0), 45.0 * kDeg, 1e-12);
  }
}

TEST(OptimumDistanceAngle, IsBelow45DegreesWhenLandingLowerAndMaximisesDistance) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> speed(1.5, 9.0), drop(0.01, 0.5);
  for (int trial = 0; trial < 200; ++trial) {
    const double v = speed(rng), h0 = 1.0, h1 = 1.0 - drop(rng);
    const double best = OptimumDistanceAngle(v, h0, h1);
    ASSERT_LT(best, 45.0 * kDeg);
    const double d = PredictFlight(v, best, h0, h1).distance_m;
    for (const double delta : {-0.01, 0.01}) {
      ASSERT_LE(PredictFlight(v, best + delta, h0, h1).distance_m, d + 1e-12);
    }
  }
  EXPECT_GT(OptimumDistanceAngle(3.0, 1.0, 1.2), 45.0 * kDeg);  // landing higher
}

TEST(AnalyzeWhatIf, TradeoffOptimumIsLowerThanTheConstantSpeedOne) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> speed(2.0, 6.0), angle(15.0, 60.0), drop(0.0, 0.3);
  for (int trial = 0; trial < 100; ++trial) {
    const TakeoffConditions c{speed(rng), angle(rng) * kDeg, 1.0, 1.0 - drop(rng)};
    const WhatIfAnalysis w = AnalyzeWhatIf(c, JumpGoal::kDistance, {});
    ASSERT_LT(w.distance_optimum_tradeoff_rad, w.distance_optimum_same_speed_rad - 1e-3);
    ASSERT_LT(w.height_optimum_tradeoff_rad, w.height_optimum_same_speed_rad - 1e-3);
    ASSERT_GE(w.best_for_goal.distance_m,
              PredictFlight(c.speed_mps, c.angle_rad, 1.0, c.landing_height_m).distance_m - 1e-9);
  }
  // Without a speed loss the two coincide.
  WhatIfOptions no_loss;
  no_loss.speed_loss_mps_per_rad = 0.0;
  const WhatIfAnalysis w = AnalyzeWhatIf({4.0, 30 * kDeg, 1.0, 0.9}, JumpGoal::kDistance, no_loss);
  EXPECT_NEAR(w.distance_optimum_tradeoff_rad, w.distance_optimum_same_speed_rad, 1e-6);
}

TEST(AnalyzeWhatIf, AdviceNamesTheGoalAndTheGain) {
  const TakeoffConditions c{4.0, 30 * kDeg, 1.0, 1.0};
  EXPECT_NE(AnalyzeWhatIf(c, JumpGoal::kHeight, {}).advice.find("cm higher"), std::string::npos);
  const TakeoffConditions shallow{4.0, 10 * kDeg, 1.0, 1.0};
  EXPECT_NE(AnalyzeWhatIf(shallow, JumpGoal::kDistance, {}).advice.find("cm further"),
            std::string::npos);
  EXPECT_NE(AnalyzeWhatIf(c, JumpGoal::kRotationTime, {}).advice.find("more in the air"),
            std::string::npos);
  // Already at the trade-off optimum.
  const WhatIfAnalysis at = AnalyzeWhatIf(c, JumpGoal::kDistance, {});
  const TakeoffConditions optimal{4.0 + 1.7 * (30 * kDeg - at.distance_optimum_tradeoff_rad),
                                  at.distance_optimum_tradeoff_rad, 1.0, 1.0};
  EXPECT_NE(AnalyzeWhatIf(optimal, JumpGoal::kDistance, {}).advice.find("already"),
            std::string::npos);
}

TEST(GoalForSkill, FollowsTheSkillVocabulary) {
  EXPECT_EQ(GoalForSkill("straight_jump"), JumpGoal::kHeight);
  EXPECT_EQ(GoalForSkill("tuck_jump"), JumpGoal::kHeight);
  EXPECT_EQ(GoalForSkill("standing_long_jump"), JumpGoal::kDistance);
  EXPECT_EQ(GoalForSkill("split_leap"), JumpGoal::kDistance);
  EXPECT_EQ(GoalForSkill("back_tuck_salto"), JumpGoal::kRotationTime);
  EXPECT_EQ(GoalForSkill("twisting_salto"), JumpGoal::kRotationTime);
  EXPECT_EQ(GoalForSkill("unknown"), JumpGoal::kHeight);
}

TEST(PredictFlight, DoesNotLandWhenTheLandingHeightIsOutOfReach) {
  const FlightOutcome o = PredictFlight(2.0, 10 * kDeg, 1.0, 1.5);
  EXPECT_FALSE(o.lands);
  EXPECT_EQ(o.distance_m, 0.0);
}

TEST(AnalyzeWhatIf, RejectsBadOptions) {
  WhatIfOptions options;
  options.angle_step_rad = 0.0;
  EXPECT_THROW(AnalyzeWhatIf({3.0, 0.5, 1.0, 1.0}, JumpGoal::kHeight, options), InvalidOptions);
  EXPECT_THROW(AnalyzeWhatIf({-1.0, 0.5, 1.0, 1.0}, JumpGoal::kHeight, {}), InvalidOptions);
}

}  // namespace
}  // namespace takeoff
