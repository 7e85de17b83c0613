#include "takeoff/pipeline/pose_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "takeoff/core/error.h"
#include "tests/pipeline/pose_file.h"

namespace takeoff::pipeline {
namespace {

using testing::MakeSyntheticSeries;
using testing::PoseFileOf;
using testing::SyntheticSeries;
using testing::SyntheticSeriesSpec;

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

SyntheticSeries OneJump(double fps) {
  SyntheticSeriesSpec spec;
  spec.fps = fps;
  spec.jumps[0].split_rad = 2.0;
  return MakeSyntheticSeries(spec);
}

TEST(AnalyzePoses, OneJumpMatchesTheTruthWithinTheIssueFloors) {
  for (const double fps : {30.0, 60.0}) {
    const SyntheticSeries synthetic = OneJump(fps);
    const testing::SyntheticJumpTruth& truth = synthetic.truth.at(0);
    // Without the recognizer (tested in tests/recognize/) the input's skill is kept.
    PoseAnalysisOptions options;
    options.recognize_skills = false;
    const PoseAnalysis result = AnalyzePoses(PoseFileOf(synthetic), options);
    ASSERT_TRUE(result.summary.success) << result.summary.message;
    ASSERT_EQ(result.analysis.jumps.size(), 1u) << "fps " << fps;
    const io::JumpRecord& jump = result.analysis.jumps[0];
    const Eigen::Vector3d& v = truth.takeoff_velocity_mps;
    const double angle_deg = std::atan2(v.z(), v.head<2>().norm()) * kDegPerRad;
    EXPECT_NEAR(jump.height_m, truth.height_m, 0.005) << "fps " << fps;
    EXPECT_NEAR(jump.flight_time_s, truth.flight_time_s, 0.005);
    EXPECT_NEAR(jump.takeoff_angle_deg, angle_deg, 0.5);
    EXPECT_NEAR(jump.takeoff_speed_mps, v.norm(), 0.01 * v.norm());
    EXPECT_NEAR(jump.distance_m, truth.distance_m, 0.01);
    EXPECT_NEAR(jump.somersault_deg, 0.0, 2.0);
    EXPECT_NEAR(jump.twist_deg, 0.0, 2.0);
    EXPECT_NEAR(jump.max_split_deg, 2.0 * kDegPerRad, 1.0);
    EXPECT_NEAR(static_cast<double>(jump.takeoff_frame), truth.takeoff_frame, 1.0);
    EXPECT_NEAR(static_cast<double>(jump.landing_frame), truth.landing_frame, 1.0);
    // The input's skill is kept, and decides the what-if goal (distance).
    EXPECT_EQ(jump.skill, io::Skill::kSplitLeap);
    EXPECT_EQ(jump.skill_confidence, 1.0);
    EXPECT_FALSE(jump.what_if.empty());
    EXPECT_FALSE(jump.what_if_tradeoff.empty());
    ASSERT_TRUE(jump.advice.has_value());
    EXPECT_NE(jump.advice->find("further"), std::string::npos) << *jump.advice;
    ASSERT_TRUE(jump.optimum_angle_deg.has_value());
    EXPECT_EQ(jump.rests_on_lost_frames, std::optional<bool>(false));
    // Every frame has a phase and joint angles; flight frames are "flight".
    EXPECT_EQ(result.analysis.format, io::AnalysisFormat::kAnalysis);
    for (const io::FrameRecord& frame : result.analysis.frames) {
      ASSERT_FALSE(frame.joint_angles_deg.empty()) << frame.frame;
      if (frame.frame > jump.takeoff_frame && frame.frame < jump.landing_frame) {
        ASSERT_EQ(frame.phase, io::Phase::kFlight) << frame.frame;
      }
    }
    // The result is a valid file (the writer refuses what the reader would).
    const std::string text = io::AnalysisToJsonText(result.analysis);
    EXPECT_EQ(io::ParseAnalysisJson(text), result.analysis);
  }
}

TEST(AnalyzePoses, JumpWithoutAnInputJumpIsUnknown) {
  io::AnalysisFile poses = PoseFileOf(OneJump(60.0));
  poses.jumps.clear();
  PoseAnalysisOptions options;
  options.recognize_skills = false;  // the fallback when there is no recognizer
  const PoseAnalysis result = AnalyzePoses(poses, options);
  ASSERT_EQ(result.analysis.jumps.size(), 1u);
  EXPECT_EQ(result.analysis.jumps[0].skill, io::Skill::kUnknown);
  EXPECT_EQ(result.analysis.jumps[0].skill_confidence, 0.0);
  ASSERT_TRUE(result.analysis.jumps[0].advice.has_value());
  EXPECT_NE(result.analysis.jumps[0].advice->find("higher"), std::string::npos);
}

TEST(AnalyzePoses, NoFlightGivesNoJumps) {
  SyntheticSeriesSpec spec;
  spec.jumps.clear();
  spec.stand_after_s = 2.0;
  const PoseAnalysis result =
      AnalyzePoses(PoseFileOf(MakeSyntheticSeries(spec)), PoseAnalysisOptions{});
  EXPECT_TRUE(result.summary.success);
  EXPECT_TRUE(result.analysis.jumps.empty());
  EXPECT_EQ(result.summary.num_jumps, 0);
  for (const io::FrameRecord& frame : result.analysis.frames) {
    ASSERT_EQ(frame.phase, io::Phase::kStand) << frame.frame;
  }
}

TEST(AnalyzePoses, LostFramesAreHonouredAndFlagged) {
  SyntheticSeries synthetic = OneJump(60.0);
  const testing::SyntheticJumpTruth truth = synthetic.truth.at(0);
  const int lost_a = (truth.takeoff_frame + truth.landing_frame) / 2;
  const int lost_b = lost_a + 1;
  testing::LoseFrame(&synthetic.series, lost_a);
  testing::LoseFrame(&synthetic.series, lost_b);
  const PoseAnalysis result = AnalyzePoses(PoseFileOf(synthetic), PoseAnalysisOptions{});
  ASSERT_EQ(result.analysis.jumps.size(), 1u);
  const io::JumpRecord& jump = result.analysis.jumps[0];
  EXPECT_EQ(jump.rests_on_lost_frames, std::optional<bool>(true));
  EXPECT_EQ(jump.num_lost_flight_frames, std::optional<int64_t>(2));
  EXPECT_EQ(result.summary.num_jumps_on_lost_frames, 1);
  EXPECT_NEAR(jump.height_m, truth.height_m, 0.005);  // the fit needs no lost frame
  for (const int k : {lost_a, lost_b}) {
    const io::FrameRecord& frame = result.analysis.frames.at(k);
    EXPECT_EQ(frame.status, io::FrameStatus::kLost);
    EXPECT_FALSE(frame.keypoints_3d.has_value()) << "invented keypoints in frame " << k;
    EXPECT_FALSE(frame.com.has_value());
    EXPECT_TRUE(frame.joint_angles_deg.empty());
    EXPECT_EQ(frame.phase, io::Phase::kOther);
  }
  EXPECT_NO_THROW(io::AnalysisToJsonText(result.analysis));
}

TEST(AnalyzePoses, TrackedFramesWithoutPosesAreLost) {
  io::AnalysisFile poses = PoseFileOf(OneJump(60.0));
  poses.frames[5].com.reset();  // tracked but without COM: not used
  const BodySeries series = BodySeriesFromAnalysisFile(poses, 60.0);
  EXPECT_FALSE(series.samples[5].valid);
  EXPECT_TRUE(series.samples[4].valid);
  EXPECT_DOUBLE_EQ(series.samples[5].time_s, 5.0 / 60.0);
}

TEST(AnalyzePoses, RefusesRepeatedFramesAndMissingFps) {
  io::AnalysisFile poses = PoseFileOf(OneJump(60.0));
  io::AnalysisFile repeated = poses;
  repeated.frames[3].frame = 2;
  EXPECT_THROW(AnalyzePoses(repeated, PoseAnalysisOptions{}), InputError);
  io::AnalysisFile no_fps = poses;
  no_fps.video.fps = 0.0;
  EXPECT_THROW(AnalyzePoses(no_fps, PoseAnalysisOptions{}), InputError);
  PoseAnalysisOptions options;
  options.fps = 60.0;
  EXPECT_EQ(AnalyzePoses(no_fps, options).analysis.jumps.size(), 1u);
  options.fps = -1.0;
  EXPECT_THROW(options.Check(), InvalidOptions);
}

}  // namespace
}  // namespace takeoff::pipeline
