#include "takeoff/synth/clip.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/video_source.h"

namespace takeoff::synth {
namespace {

std::string TempDir(const std::string& name) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           ("takeoff_synth_" + name + "_" + std::to_string(::getpid())))
                              .string();
  std::filesystem::remove_all(dir);
  return dir;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

ClipOptions SmallClip(io::Skill skill, uint32_t seed) {
  ClipOptions options;
  options.skill = skill;
  options.seed = seed;
  options.blur_samples = 1;
  return options;
}

TEST(WriteClip, WritesVideoCameraTruthAndMasks) {
  const std::string dir = TempDir("files");
  const ClipSummary summary = WriteClip(SmallClip(io::Skill::kBackTuckSalto, 2), dir);
  ASSERT_GT(summary.frames, 30);
  const io::AnalysisFile truth = io::ReadAnalysisFile(dir + "/truth.json");
  EXPECT_EQ(truth.format, io::AnalysisFormat::kTruth);
  ASSERT_EQ(static_cast<int>(truth.frames.size()), summary.frames);
  ASSERT_EQ(truth.jumps.size(), 1u);
  const io::JumpRecord& jump = truth.jumps[0];
  EXPECT_EQ(jump.skill, io::Skill::kBackTuckSalto);
  EXPECT_NEAR(jump.flight_time_s, jump.landing_time_s - jump.takeoff_time_s, 1e-9);
  const double vz = jump.takeoff_velocity_mps.z();
  EXPECT_NEAR(jump.height_m, vz * vz / (2 * 9.81), 1e-3);
  EXPECT_NEAR(jump.somersault_deg, 360.0, 20.0);
  EXPECT_LT(jump.takeoff_frame, jump.landing_frame);
  EXPECT_EQ(truth.frames[jump.takeoff_frame].phase, io::Phase::kTakeoff);
  EXPECT_EQ(truth.frames[jump.takeoff_frame + 1].phase, io::Phase::kFlight);
  EXPECT_EQ(truth.frames[jump.landing_frame].phase, io::Phase::kLanding);
  EXPECT_FALSE(jump.what_if.empty());

  auto source = io::OpenVideo(dir + "/clip.mp4");
  EXPECT_EQ(source->properties().width, 320);
  EXPECT_EQ(source->properties().height, 240);
  EXPECT_TRUE(std::filesystem::exists(dir + "/camera.json"));
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir + "/masks"),
                          std::filesystem::directory_iterator{}),
            summary.frames);
  std::filesystem::remove_all(dir);
}

TEST(WriteClip, TruthKeypointsLieInsideTheTrueSilhouette) {
  for (io::Skill skill : {io::Skill::kStraightJump, io::Skill::kSplitLeap, io::Skill::kTwistingSalto,
                          io::Skill::kFlicFlac}) {
    const std::string dir = TempDir("inside");
    WriteClip(SmallClip(skill, 7), dir);
    const io::AnalysisFile truth = io::ReadAnalysisFile(dir + "/truth.json");
    int inside = 0, total = 0;
    for (const io::FrameRecord& frame : truth.frames) {
      char name[32];
      std::snprintf(name, sizeof(name), "/masks/%04d.png", static_cast<int>(frame.frame));
      const cv::Mat mask = cv::imread(dir + name, cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(mask.empty());
      ASSERT_TRUE(frame.keypoints_2d.has_value());
      for (const Eigen::Vector2d& uv : *frame.keypoints_2d) {
        const int u = static_cast<int>(std::floor(uv.x()));
        const int v = static_cast<int>(std::floor(uv.y()));
        ++total;
        if (u >= 0 && v >= 0 && u < mask.cols && v < mask.rows && mask.at<uint8_t>(v, u) > 0) ++inside;
      }
    }
    EXPECT_GE(static_cast<double>(inside) / total, 0.98) << io::kSkillNames[static_cast<int>(skill)];
    std::filesystem::remove_all(dir);
  }
}

TEST(WriteClip, SameSeedGivesTheSameClip) {
  const std::string a = TempDir("seed_a"), b = TempDir("seed_b");
  WriteClip(SmallClip(io::Skill::kTuckJump, 11), a);
  WriteClip(SmallClip(io::Skill::kTuckJump, 11), b);
  EXPECT_EQ(Slurp(a + "/truth.json"), Slurp(b + "/truth.json"));
  EXPECT_EQ(Slurp(a + "/masks/0040.png"), Slurp(b + "/masks/0040.png"));
  EXPECT_EQ(Slurp(a + "/camera.json"), Slurp(b + "/camera.json"));
  std::filesystem::remove_all(a);
  std::filesystem::remove_all(b);
}

TEST(ClipOptions, RejectsNonsense) {
  ClipOptions options;
  options.width = 0;
  EXPECT_THROW(options.Check(), InvalidOptions);
  options = ClipOptions{};
  options.athlete_height_m = -1.7;
  EXPECT_THROW(options.Check(), InvalidOptions);
  options = ClipOptions{};
  options.skill = io::Skill::kUnknown;
  EXPECT_THROW(options.Check(), InvalidOptions);
}

}  // namespace
}  // namespace takeoff::synth
