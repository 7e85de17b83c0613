#include "takeoff/eval/evaluate.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "takeoff/core/error.h"
#include "takeoff/eval/flexion_angles.h"
#include "takeoff/eval/report.h"
#include "takeoff/eval/similarity.h"
#include "tests/eval/eval_fixture.h"

namespace takeoff::eval {
namespace {

using testing::MakeTruth;

constexpr double kTol = 1e-9;

int MetricIndex(std::string_view name) {
  for (int m = 0; m < kNumJumpMetrics; ++m) {
    if (kJumpMetricNames[m] == name) return m;
  }
  ADD_FAILURE() << "no jump metric " << name;
  return 0;
}

TEST(Evaluate, TruthAgainstItselfGivesZeroErrorsAndPerfectSkill) {
  const io::AnalysisFile truth = MakeTruth();
  const ClipEval c = EvaluateClip(truth, truth, EvalOptions{});
  const ClipSummary& s = c.summary;
  EXPECT_EQ(c.num_truth_frames, 20);
  EXPECT_EQ(c.num_tracked_frames, 20);
  EXPECT_EQ(*s.fraction_tracked, 1.0);
  EXPECT_EQ(*s.error_2d_px, 0.0);
  EXPECT_EQ(*s.pck, 1.0);
  EXPECT_EQ(*s.mpjpe_mm, 0.0);
  EXPECT_EQ(*s.pa_mpjpe_mm, 0.0);
  EXPECT_EQ(*s.com_error_mm, 0.0);
  EXPECT_EQ(*s.knee_rmse_deg, 0.0);
  EXPECT_EQ(*s.hip_rmse_deg, 0.0);
  EXPECT_EQ(*s.elbow_rmse_deg, 0.0);
  EXPECT_EQ(*s.shoulder_rmse_deg, 0.0);
  EXPECT_EQ(*s.jump_recall, 1.0);
  EXPECT_EQ(*s.skill_accuracy, 1.0);
  EXPECT_EQ(*s.phase_recall, 1.0);
  EXPECT_EQ(*s.phase_error_frames, 0.0);
  ASSERT_EQ(c.jumps.size(), 1u);
  EXPECT_TRUE(c.jumps[0].skill_match);
  for (int m = 0; m < kNumJumpMetrics; ++m) {
    ASSERT_TRUE(c.jumps[0].errors[m]) << kJumpMetricNames[m];
    EXPECT_EQ(*c.jumps[0].errors[m], 0.0) << kJumpMetricNames[m];
    EXPECT_EQ(*s.jump_metric_mae[m], 0.0) << kJumpMetricNames[m];
  }
  EXPECT_EQ(c.phase_boundaries.size(), 4u);  // stand>crouch>takeoff>flight>landing
}

TEST(Evaluate, ConstantShiftOf3dKeypointsIsRemovedByAlignmentButNotFromCom) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  const Eigen::Vector3d offset(0.1, -0.2, 0.3);
  for (io::FrameRecord& f : result.frames) {
    for (Eigen::Vector3d& p : *f.keypoints_3d) p += offset;
    *f.com += offset;
  }
  const ClipSummary s = EvaluateClip(truth, result, EvalOptions{}).summary;
  EXPECT_NEAR(*s.mpjpe_mm, 0.0, 1e-6);
  EXPECT_NEAR(*s.pa_mpjpe_mm, 0.0, 1e-6);
  EXPECT_NEAR(*s.com_error_mm, 1000.0 * offset.norm(), 1e-6);
  EXPECT_NEAR(*s.knee_rmse_deg, 0.0, 1e-6);
  EXPECT_NEAR(*s.shoulder_rmse_deg, 0.0, 1e-6);
  EXPECT_EQ(*s.error_2d_px, 0.0);
}

TEST(Evaluate, TwoDimensionalShiftOfThreeFourGivesFivePixels) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  for (io::FrameRecord& f : result.frames) {
    for (Eigen::Vector2d& p : *f.keypoints_2d) p += Eigen::Vector2d(3.0, 4.0);
  }
  const ClipSummary s = EvaluateClip(truth, result, EvalOptions{}).summary;
  EXPECT_NEAR(*s.error_2d_px, 5.0, kTol);
  // The athlete is about 100 px tall here, so 5 px is inside the 5 % radius
  // only where the chain is at least 100 px long; either way PCK is in [0, 1].
  EXPECT_GE(*s.pck, 0.0);
  EXPECT_LE(*s.pck, 1.0);
  EXPECT_EQ(*s.mpjpe_mm, 0.0);
}

TEST(Evaluate, PckMissesWhenErrorExceedsFivePercentOfHeight) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  for (io::FrameRecord& f : result.frames) {
    for (Eigen::Vector2d& p : *f.keypoints_2d) p += Eigen::Vector2d(0.0, 200.0);
  }
  EXPECT_EQ(*EvaluateClip(truth, result, EvalOptions{}).summary.pck, 0.0);
}

TEST(Evaluate, JumpHeightOffsetIsReportedAsItsError) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  result.jumps[0].height_m += 0.05;
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  const int h = MetricIndex("height_m");
  EXPECT_NEAR(*c.jumps[0].errors[h], 0.05, kTol);
  EXPECT_NEAR(*c.summary.jump_metric_mae[h], 0.05, kTol);
  EXPECT_EQ(*c.jumps[0].errors[MetricIndex("distance_m")], 0.0);
  EXPECT_TRUE(c.jumps[0].skill_match);
}

TEST(Evaluate, VelocityComponentsAreComparedSeparately) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  result.jumps[0].takeoff_velocity_mps.y() -= 0.3;
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  EXPECT_NEAR(*c.jumps[0].errors[MetricIndex("takeoff_velocity_y_mps")], -0.3, kTol);
  EXPECT_EQ(*c.jumps[0].errors[MetricIndex("takeoff_velocity_x_mps")], 0.0);
}

TEST(Evaluate, ChangedSkillIsAMismatch) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  result.jumps[0].skill = io::Skill::kTuckJump;
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  EXPECT_FALSE(c.jumps[0].skill_match);
  EXPECT_EQ(*c.jumps[0].result_skill, io::Skill::kTuckJump);
  EXPECT_EQ(*c.summary.skill_accuracy, 0.0);
  EXPECT_EQ(*c.summary.jump_recall, 1.0);
}

TEST(Evaluate, PhasesShiftedByTwoFramesGiveBoundaryErrorTwo) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  for (size_t i = 0; i < result.frames.size(); ++i) {
    result.frames[i].phase = truth.frames[i < 2 ? 0 : i - 2].phase;
  }
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  ASSERT_EQ(c.phase_boundaries.size(), 4u);
  for (const PhaseBoundaryEval& b : c.phase_boundaries) {
    ASSERT_TRUE(b.error_frames);
    EXPECT_EQ(*b.error_frames, 2);
  }
  EXPECT_EQ(*c.summary.phase_error_frames, 2.0);
  EXPECT_EQ(*c.summary.phase_recall, 1.0);
}

TEST(Evaluate, MissingPhaseChangeIsAMiss) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  for (io::FrameRecord& f : result.frames) {
    if (f.phase == io::Phase::kTakeoff) f.phase = io::Phase::kCrouch;
  }
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  EXPECT_EQ(*c.summary.phase_recall, 0.5);  // stand>crouch and flight>landing found
  EXPECT_EQ(*c.summary.phase_error_frames, 0.0);
}

TEST(Evaluate, HalfTheFramesLostGivesHalfTracked) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  for (size_t i = 0; i < result.frames.size(); i += 2) {
    result.frames[i].status = io::FrameStatus::kLost;
    result.frames[i].keypoints_2d.reset();
    result.frames[i].keypoints_3d.reset();
    result.frames[i].com.reset();
  }
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  EXPECT_EQ(c.num_tracked_frames, 10);
  EXPECT_EQ(*c.summary.fraction_tracked, 0.5);
  EXPECT_EQ(*c.summary.pck, 0.5);
  EXPECT_EQ(*c.summary.error_2d_px, 0.0);  // over the tracked frames
  EXPECT_EQ(*c.summary.mpjpe_mm, 0.0);
}

TEST(Evaluate, FramesMissingFromTheResultCountAsNotTracked) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  result.frames.resize(5);
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  EXPECT_EQ(*c.summary.fraction_tracked, 0.25);
  EXPECT_EQ(*c.summary.pck, 0.25);
}

TEST(Evaluate, TrackedStatusWithoutKeypointsIsNotTracked) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  result.frames[3].keypoints_3d.reset();
  result.frames[4].status = io::FrameStatus::kInitialising;
  EXPECT_EQ(EvaluateClip(truth, result, EvalOptions{}).num_tracked_frames, 18);
}

TEST(Evaluate, RandomSimilarityOf3dKeypointsGivesZeroPaMpjpe) {
  const io::AnalysisFile truth = MakeTruth();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(3.0 * unit(rng), Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized())
            .toRotationMatrix();
    const double scale = 1.0 + 0.5 * unit(rng);
    const Eigen::Vector3d translation(unit(rng), unit(rng), unit(rng));
    io::AnalysisFile result = truth;
    for (io::FrameRecord& f : result.frames) {
      for (Eigen::Vector3d& p : *f.keypoints_3d) p = scale * rotation * p + translation;
    }
    const ClipSummary s = EvaluateClip(truth, result, EvalOptions{}).summary;
    ASSERT_NEAR(*s.pa_mpjpe_mm, 0.0, 1e-6) << "trial " << trial;
    ASSERT_GT(*s.mpjpe_mm, 0.0);
  }
}

TEST(Evaluate, MissingJumpIsAMiss) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  result.jumps.clear();
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  ASSERT_EQ(c.jumps.size(), 1u);
  EXPECT_FALSE(c.jumps[0].result_index);
  EXPECT_FALSE(c.jumps[0].result_skill);
  EXPECT_FALSE(c.jumps[0].skill_match);
  for (const auto& e : c.jumps[0].errors) EXPECT_FALSE(e);
  EXPECT_EQ(*c.summary.jump_recall, 0.0);
  EXPECT_EQ(*c.summary.skill_accuracy, 0.0);
  for (const auto& mae : c.summary.jump_metric_mae) EXPECT_FALSE(mae);
}

TEST(Evaluate, JumpThatDoesNotOverlapIsAMiss) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  result.jumps[0].start_frame = result.jumps[0].takeoff_frame = 17;
  result.jumps[0].landing_frame = result.jumps[0].end_frame = 19;
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  EXPECT_FALSE(c.jumps[0].result_index);
  EXPECT_EQ(c.num_result_jumps, 1);
}

TEST(Evaluate, JumpsMatchOneToOneByLargestOverlap) {
  io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile result = truth;
  io::JumpRecord small = truth.jumps[0];
  small.takeoff_frame = 15;
  small.skill = io::Skill::kPikeJump;
  result.jumps.insert(result.jumps.begin(), small);  // overlaps by 2 frames only
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  EXPECT_EQ(*c.jumps[0].result_index, 1);
  EXPECT_TRUE(c.jumps[0].skill_match);
}

TEST(Evaluate, EmptyResultFramesDoNotCrash) {
  const io::AnalysisFile truth = MakeTruth();
  const io::AnalysisFile result;  // no frames, no jumps
  const ClipEval c = EvaluateClip(truth, result, EvalOptions{});
  EXPECT_EQ(*c.summary.fraction_tracked, 0.0);
  EXPECT_EQ(*c.summary.pck, 0.0);
  EXPECT_FALSE(c.summary.error_2d_px);
  EXPECT_FALSE(c.summary.mpjpe_mm);
  EXPECT_FALSE(c.summary.pa_mpjpe_mm);
  EXPECT_FALSE(c.summary.com_error_mm);
  EXPECT_FALSE(c.summary.knee_rmse_deg);
  EXPECT_EQ(*c.summary.jump_recall, 0.0);
  EXPECT_EQ(*c.summary.phase_recall, 0.0);
  EXPECT_FALSE(c.summary.phase_error_frames);
  EXPECT_NE(FormatReportTable(Aggregate({c})).find("mean"), std::string::npos);
}

TEST(Evaluate, TruthWithoutFramesOrJumpsLeavesMeasuresUndefined) {
  io::AnalysisFile truth = MakeTruth();
  truth.frames.clear();
  truth.jumps.clear();
  const ClipEval c = EvaluateClip(truth, MakeTruth(), EvalOptions{});
  EXPECT_FALSE(c.summary.fraction_tracked);
  EXPECT_FALSE(c.summary.pck);
  EXPECT_FALSE(c.summary.skill_accuracy);
  EXPECT_FALSE(c.summary.phase_recall);
}

TEST(Evaluate, ThrowsWhenTruthIsNotTakeoffTruth) {
  io::AnalysisFile truth = MakeTruth();
  truth.format = io::AnalysisFormat::kAnalysis;
  EXPECT_THROW(EvaluateClip(truth, truth, EvalOptions{}), InputError);
}

TEST(EvalOptions, CheckRejectsNonPositivePckFraction) {
  EvalOptions options;
  options.pck_fraction = 0.0;
  EXPECT_THROW(options.Check(), InvalidOptions);
  options.pck_fraction = 0.05;
  EXPECT_NO_THROW(options.Check());
}

TEST(Aggregate, MeanRowAveragesDefinedValues) {
  const io::AnalysisFile truth = MakeTruth();
  io::AnalysisFile half = truth;
  for (size_t i = 0; i < half.frames.size(); i += 2) half.frames[i].status = io::FrameStatus::kLost;
  const EvalReport report = Aggregate({EvaluateClip(truth, truth, EvalOptions{}, "a"),
                                       EvaluateClip(truth, half, EvalOptions{}, "b"),
                                       EvaluateClip(truth, io::AnalysisFile{}, EvalOptions{}, "c")});
  ASSERT_EQ(report.clips.size(), 3u);
  EXPECT_NEAR(*report.mean.fraction_tracked, 0.5, kTol);  // (1 + 0.5 + 0) / 3
  EXPECT_EQ(*report.mean.mpjpe_mm, 0.0);                  // clip c has none
  EXPECT_NEAR(*report.mean.jump_recall, 2.0 / 3.0, kTol);
}

TEST(Evaluate, SingleClipReportHasOneRowAndEqualMean) {
  const io::AnalysisFile truth = MakeTruth();
  const EvalReport report = Evaluate(truth, truth, EvalOptions{});
  ASSERT_EQ(report.clips.size(), 1u);
  EXPECT_EQ(report.mean.pck, report.clips[0].summary.pck);
}

TEST(Report, JsonHoldsClipsAndMeanWithNullsForUndefined) {
  const io::AnalysisFile truth = MakeTruth();
  const EvalReport report = Aggregate({EvaluateClip(truth, io::AnalysisFile{}, EvalOptions{}, "x")});
  const nlohmann::json j = nlohmann::json::parse(ReportToJsonText(report));
  EXPECT_EQ(j["format"], "takeoff-eval");
  ASSERT_EQ(j["clips"].size(), 1u);
  EXPECT_EQ(j["clips"][0]["clip"], "x");
  EXPECT_TRUE(j["clips"][0]["summary"]["mpjpe_mm"].is_null());
  EXPECT_EQ(j["clips"][0]["summary"]["fraction_tracked"], 0.0);
  EXPECT_TRUE(j["clips"][0]["jumps"][0]["result_index"].is_null());
  EXPECT_TRUE(j["mean"]["jump_metric_mae"].contains("height_m"));
}

TEST(AlignSimilarity, RecoversScaleRotationAndTranslation) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Eigen::Vector3d> source, target;
    const Eigen::Matrix3d rotation = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const double scale = 0.5 + std::abs(unit(rng));
    const Eigen::Vector3d translation(unit(rng), unit(rng), unit(rng));
    for (int i = 0; i < 17; ++i) {
      source.emplace_back(unit(rng), unit(rng), unit(rng));
      target.push_back(scale * rotation * source.back() + translation);
    }
    const Similarity3d s = AlignSimilarity(source, target);
    ASSERT_NEAR(s.scale, scale, 1e-9);
    ASSERT_LT((s.rotation - rotation).norm(), 1e-9);
    ASSERT_LT((s.translation - translation).norm(), 1e-9);
  }
}

TEST(AlignSimilarity, DegenerateSourceGivesCentroidTranslation) {
  const std::vector<Eigen::Vector3d> source(5, Eigen::Vector3d(1.0, 2.0, 3.0));
  const std::vector<Eigen::Vector3d> target(5, Eigen::Vector3d(0.0, 0.0, 0.0));
  const Similarity3d s = AlignSimilarity(source, target);
  EXPECT_EQ(s.scale, 1.0);
  EXPECT_LT((s * source[0]).norm(), 1e-12);
}

TEST(FlexionAngles, StraightLimbsAreZeroAndRightAnglesNinety) {
  io::Keypoints3d k = testing::SkeletonAt(0.0, 0.0, 0.0);
  FlexionAnglesDeg a = FlexionAnglesFromKeypoints(k);
  // Upper arms hang straight down in the fixture: zero shoulder flexion.
  EXPECT_NEAR(a[static_cast<int>(AngleFamily::kShoulder)][1], 0.0, 1e-9);
  // A straight right arm: zero elbow flexion.
  k[16] = k[14] + 2.0 * (k[15] - k[14]);
  EXPECT_NEAR(FlexionAnglesFromKeypoints(k)[static_cast<int>(AngleFamily::kElbow)][1], 0.0, 1e-6);
  // Right forearm forward, upper arm down: 90 deg elbow flexion.
  k[16] = k[15] + Eigen::Vector3d(0.0, 0.25, 0.0);
  // Left upper arm straight forward: 90 deg shoulder flexion.
  k[12] = k[11] + Eigen::Vector3d(0.0, 0.25, 0.0);
  k[13] = k[12] + Eigen::Vector3d(0.0, 0.25, 0.0);
  // Right thigh forward and horizontal, shank down: hip 90, knee 90.
  k[6] = k[5] + Eigen::Vector3d(0.0, 0.4, 0.0);
  k[7] = k[6] + Eigen::Vector3d(0.0, 0.0, -0.4);
  a = FlexionAnglesFromKeypoints(k);
  EXPECT_NEAR(a[static_cast<int>(AngleFamily::kElbow)][1], 90.0, 1e-9);
  EXPECT_NEAR(a[static_cast<int>(AngleFamily::kShoulder)][0], 90.0, 1e-9);
  EXPECT_NEAR(a[static_cast<int>(AngleFamily::kHip)][1], 90.0, 1e-9);
  EXPECT_NEAR(a[static_cast<int>(AngleFamily::kKnee)][1], 90.0, 1e-9);
  // Arm raised overhead and behind the head: shoulder flexion past 180.
  k[12] = k[11] + Eigen::Vector3d(0.0, -0.1, 0.25);
  EXPECT_GT(FlexionAnglesFromKeypoints(k)[static_cast<int>(AngleFamily::kShoulder)][0], 180.0);
}

TEST(FlexionAngles, DifferenceWrapsAround) {
  EXPECT_DOUBLE_EQ(AngleDifferenceDeg(179.0, -179.0), -2.0);
  EXPECT_DOUBLE_EQ(AngleDifferenceDeg(-179.0, 179.0), 2.0);
  EXPECT_DOUBLE_EQ(AngleDifferenceDeg(10.0, 4.0), 6.0);
}

}  // namespace
}  // namespace takeoff::eval
