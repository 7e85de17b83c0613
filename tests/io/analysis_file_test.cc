#include "takeoff/io/analysis_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tests/testing/temp_dir.h"
#include "takeoff/core/error.h"

namespace takeoff::io {
namespace {

// A complete analysis with random values, every optional filled in some
// frames and null in others.
AnalysisFile RandomAnalysis(std::mt19937* rng, AnalysisFormat format) {
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  AnalysisFile a;
  a.format = format;
  a.video = {"clips/run 1.mp4", 29.97, 320, 240, 12};
  a.camera.image_width = 320;
  a.camera.image_height = 240;
  a.camera.fx = 277.1;
  a.camera.fy = 277.3;
  a.camera.cx = 160.2;
  a.camera.cy = 119.9;
  a.camera.pose = CameraPose{1.1, -4.0, 0.5};
  a.athlete = {1.65, 55.0, Sex::kFemale};
  for (int k = 0; k < 12; ++k) {
    FrameRecord f;
    f.frame = k;
    f.time_s = k / 29.97;
    f.status = k < 2 ? FrameStatus::kInitialising : (k == 7 ? FrameStatus::kLost : FrameStatus::kTracked);
    f.confidence = unit(*rng);
    if (f.status == FrameStatus::kTracked) {
      Keypoints2d k2;
      Keypoints3d k3;
      for (auto& p : k2) p = Eigen::Vector2d(u(*rng) * 50, u(*rng) * 50);
      for (auto& p : k3) p = Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
      f.keypoints_2d = k2;
      f.keypoints_3d = k3;
      f.com = Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
      f.principal_axis = Eigen::Vector3d(u(*rng), u(*rng), u(*rng)).normalized();
      f.joint_angles_deg = {{"l_knee_flexion", u(*rng) * 30}, {"r_hip_flexion", u(*rng)}};
    }
    f.phase = static_cast<Phase>(k % 7);
    a.frames.push_back(f);
  }
  JumpRecord j;
  j.skill = Skill::kSplitLeap;
  j.skill_confidence = 0.97;
  j.start_frame = 2;
  j.takeoff_frame = 4;
  j.landing_frame = 8;
  j.end_frame = 11;
  j.takeoff_time_s = 0.1401;
  j.landing_time_s = 0.2702;
  j.flight_time_s = 0.1301;
  j.takeoff_velocity_mps = Eigen::Vector3d(0.0, 2.9, 2.85);
  j.takeoff_speed_mps = 4.07;
  j.takeoff_angle_deg = 44.5;
  j.height_m = 0.414;
  j.height_from_flight_time_m = 0.4141;
  j.com_peak_height_m = 1.52;
  j.distance_m = 1.69;
  j.somersault_deg = -12.5;
  j.twist_deg = 370.0;
  j.max_split_deg = 171.0;
  j.base_of_support_at_takeoff_m = 0.24;
  j.what_if = {{40.0, 0.35, 1.75, 0.53}, {50.0, 0.45, 1.6, 0.61}};
  a.jumps.push_back(j);
  return a;
}

std::string ParseError(const std::string& text) {
  try {
    ParseAnalysisJson(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AnalysisFile, RoundTripsExactlyForBothFormats) {
  std::mt19937 rng(7);
  testing::TempDir dir;
  for (const AnalysisFormat format : {AnalysisFormat::kAnalysis, AnalysisFormat::kTruth}) {
    for (int trial = 0; trial < 5; ++trial) {
      const AnalysisFile written = RandomAnalysis(&rng, format);
      WriteAnalysisFile(dir.File("analysis.json"), written);
      const AnalysisFile read = ReadAnalysisFile(dir.File("analysis.json"));
      ASSERT_EQ(read, written) << "trial " << trial;
    }
  }
}

TEST(AnalysisFile, RoundTripsOptionalJumpFields) {
  std::mt19937 rng(3);
  testing::TempDir dir;
  AnalysisFile written = RandomAnalysis(&rng, AnalysisFormat::kAnalysis);
  JumpRecord& j = written.jumps.at(0);
  j.advice = "At 61\u00b0 you would have gone 17 cm higher.";
  j.optimum_angle_deg = 61.25;
  j.rests_on_lost_frames = true;
  j.num_lost_flight_frames = 2;
  j.what_if_tradeoff = {{{40.0, 0.3, 1.6, 0.5}, 3.1}, {{50.0, 0.4, 1.5, 0.6}, 2.8}};
  WriteAnalysisFile(dir.File("analysis.json"), written);
  EXPECT_EQ(ReadAnalysisFile(dir.File("analysis.json")), written);
  j.rests_on_lost_frames = false;
  j.advice.reset();
  WriteAnalysisFile(dir.File("analysis.json"), written);
  EXPECT_EQ(ReadAnalysisFile(dir.File("analysis.json")), written);
}

TEST(AnalysisFile, WritesFormatsFieldNames) {
  std::mt19937 rng(1);
  const std::string text = AnalysisToJsonText(RandomAnalysis(&rng, AnalysisFormat::kTruth));
  for (const char* field :
       {"\"format\": \"takeoff-truth\"", "\"version\": 1", "\"keypoints\":", "\"frames\":",
        "\"time_s\":", "\"status\":\"lost\"", "\"keypoints_2d\":null", "\"principal_axis\":",
        "\"joint_angles_deg\":", "\"skill\":\"split_leap\"", "\"takeoff_velocity_mps\":",
        "\"height_from_flight_time_m\":", "\"base_of_support_at_takeoff_m\":", "\"what_if\":",
        "\"pose\":{\"height_m\":1.1", "\"sex\":\"female\"", "\"r_wrist\"]"}) {
    EXPECT_NE(text.find(field), std::string::npos) << field;
  }
}

TEST(AnalysisFile, EmptyFramesAndJumpsRoundTrip) {
  std::mt19937 rng(2);
  AnalysisFile a = RandomAnalysis(&rng, AnalysisFormat::kAnalysis);
  a.frames.clear();
  a.jumps.clear();
  EXPECT_EQ(ParseAnalysisJson(AnalysisToJsonText(a)), a);
}

// The text of a valid analysis with one substring replaced.
std::string Edited(const std::string& from, const std::string& to) {
  std::mt19937 rng(3);
  std::string text = AnalysisToJsonText(RandomAnalysis(&rng, AnalysisFormat::kAnalysis));
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(AnalysisFile, ShortKeypointListNamesFrameAndCount) {
  std::mt19937 rng(3);
  AnalysisFile a = RandomAnalysis(&rng, AnalysisFormat::kAnalysis);
  std::string text = AnalysisToJsonText(a);
  // Drop the first pair of frame 3's keypoints_2d.
  const auto frame3 = text.find("{\"frame\":3,");
  const auto pairs = text.find("\"keypoints_2d\":[[", frame3) + 16;
  const auto end = text.find("],", pairs) + 2;
  text.erase(pairs, end - pairs);
  EXPECT_EQ(ParseError(text), "analysis.json: .frames[3].keypoints_2d must be 17 pairs, got 16");
}

TEST(AnalysisFile, BadValuesNameTheirPath) {
  EXPECT_EQ(ParseError(Edited("\"format\": \"takeoff-analysis\"", "\"format\": \"takeoff\"")),
            "analysis.json: .format must be one of \"takeoff-analysis\" or \"takeoff-truth\", got "
            "\"takeoff\"");
  EXPECT_EQ(ParseError(Edited("\"version\": 1", "\"version\": 2")),
            "analysis.json: .version must be 1 (the only version this program reads), got 2");
  EXPECT_EQ(ParseError(Edited("\"status\":\"lost\"", "\"status\":\"gone\"")),
            "analysis.json: .frames[7].status must be one of \"initialising\", \"tracked\" or "
            "\"lost\", got \"gone\"");
  EXPECT_EQ(ParseError(Edited("\"phase\":\"stand\"", "\"phase\":7")).rfind(
                "analysis.json: .frames[0].phase must be one of \"stand\",", 0),
            0u);
  EXPECT_EQ(ParseError(Edited("\"skill\":\"split_leap\"", "\"skill\":\"leap\"")).rfind(
                "analysis.json: .jumps[0].skill must be one of", 0),
            0u);
  EXPECT_EQ(ParseError(Edited("\"fps\":29.97", "\"fps\":-1")),
            "analysis.json: .video.fps must be a positive number, got -1");
  EXPECT_EQ(ParseError(Edited("\"fx\":277.1", "\"fx\":null")),
            "analysis.json: .camera.fx must be a positive number, got null");
  EXPECT_EQ(ParseError(Edited("\"sex\":\"female\"", "\"sex\":\"f\"")),
            "analysis.json: .athlete.sex must be one of \"female\" or \"male\", got \"f\"");
  EXPECT_EQ(ParseError(Edited("\"pelvis\"", "\"hips\"")),
            "analysis.json: .keypoints[0] must be \"pelvis\" (formats.md keypoint order), got "
            "\"hips\"");
  EXPECT_EQ(ParseError(Edited("\"takeoff_frame\":4", "\"takeoff_frame\":1")),
            "analysis.json: .jumps[0].takeoff_frame must be an integer in [2, 1000000000], got 1");
  EXPECT_EQ(ParseError(Edited("\"frame\":5,", "\"frame\":4,")),
            "analysis.json: .frames[5].frame must be greater than the previous frame's 4, got 4");
  EXPECT_EQ(ParseError(Edited("{\"frame\":0,", "{")), "analysis.json: .frames[0].frame is missing");
  EXPECT_EQ(ParseError(Edited("\"what_if\":[{", "\"what_if\":[{\"x\":1,")), "");  // extra fields are fine
  EXPECT_EQ(ParseError(Edited(",\"what_if\":[{\"takeoff_angle_deg\":40.0", ",\"what_if\":[{\"takeoff_angle_deg\":\"40\"")),
            "analysis.json: .jumps[0].what_if[0].takeoff_angle_deg must be a number in [-90, 90], got \"40\"");
}

TEST(AnalysisFile, CameraWithoutPoseIsRejected) {
  std::mt19937 rng(4);
  AnalysisFile a = RandomAnalysis(&rng, AnalysisFormat::kAnalysis);
  a.camera.pose.reset();
  EXPECT_THROW(AnalysisToJsonText(a), LogicError);
}

TEST(AnalysisFile, WriterRefusesNanAndLeavesNoFile) {
  std::mt19937 rng(5);
  testing::TempDir dir;
  AnalysisFile a = RandomAnalysis(&rng, AnalysisFormat::kAnalysis);
  (*a.frames[3].com)[1] = std::numeric_limits<double>::quiet_NaN();
  try {
    WriteAnalysisFile(dir.File("analysis.json"), a);
    FAIL();
  } catch (const LogicError& e) {
    EXPECT_NE(std::string(e.what()).find(".frames[3].com[1] must be a number, got null"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(AnalysisFile, ReadsFuzzSeeds) {
  const std::string corpus = std::string(TAKEOFF_SOURCE_DIR) + "/fuzz/corpus/analysis/";
  EXPECT_EQ(ReadAnalysisFile(corpus + "valid.json").frames.size(), 3u);
  EXPECT_EQ(ReadAnalysisFile(corpus + "truth.json").format, AnalysisFormat::kTruth);
  try {
    ReadAnalysisFile(corpus + "short_keypoints.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              corpus + "short_keypoints.json: .frames[1].keypoints_2d must be 17 pairs, got 16");
  }
}

TEST(AnalysisFile, NullablesMayBeAbsent) {
  const std::string text = Edited("\"keypoints_2d\":null,\"keypoints_3d\":null,\"com\":null,"
                                  "\"principal_axis\":null,",
                                  "");
  EXPECT_EQ(ParseError(text), "");
}

}  // namespace
}  // namespace takeoff::io
