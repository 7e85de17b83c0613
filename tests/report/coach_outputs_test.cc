// WriteCoachOutputs: every file from an analysis and its video; a failure
// leaves earlier outputs as they were and no half-written file.

#include "takeoff/report/coach_outputs.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "takeoff/core/error.h"
#include "takeoff/io/video_source.h"
#include "takeoff/report/history.h"
#include "tests/report/synthetic_analysis.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff::report {
namespace {

using testing::SyntheticAnalysis;
using testing::TempDir;

TEST(WriteCoachOutputs, WritesEveryFileAndLogsTheAnalysis) {
  TempDir dir;
  const io::AnalysisFile a = SyntheticAnalysis();
  testing::WriteTestVideo(dir.File("clip.mp4"), 60, 320, 240, 30.0);
  CoachOutputOptions options;
  options.athlete_name = "Ann";
  options.history_db = dir.File("history.db");
  int64_t progress = 0;
  options.progress = [&](int64_t done, int64_t) { progress = done; };
  const CoachOutputSummary summary =
      WriteCoachOutputs(a, dir.File("clip.mp4"), dir.File("out"), options);
  EXPECT_TRUE(summary.success);
  EXPECT_EQ(summary.overlay_frames, 60);
  EXPECT_EQ(progress, 60);
  ASSERT_TRUE(summary.session_id.has_value());
  const std::vector<std::string> expected = {"frames.csv", "keypoints.trc", "overlay.mp4",
                                             "report.html", "skeleton.bvh"};
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.File("out"))) {
    names.push_back(e.path().filename().string());
    EXPECT_GT(std::filesystem::file_size(e.path()), 100u) << names.back();
  }
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, expected);
  // The overlay opens and has every frame at the scaled size with the panel.
  const auto video = io::OpenVideo(dir.File("out/overlay.mp4"));
  EXPECT_EQ(video->properties().height, 480);
  EXPECT_EQ(video->properties().width, 880);
  cv::Mat frame;
  int frames = 0;
  while (video->Read(&frame, nullptr)) ++frames;
  EXPECT_EQ(frames, 60);
  // The report carries the three key frames of the jump as pictures.
  const std::string html = testing::Slurp(dir.File("out/report.html"));
  size_t pictures = 0;
  for (size_t at = html.find("data:image/jpeg;base64,"); at != std::string::npos;
       at = html.find("data:image/jpeg;base64,", at + 1)) {
    ++pictures;
  }
  EXPECT_EQ(pictures, 3u);
  EXPECT_EQ(HistoryDb(dir.File("history.db")).Jumps(std::string("Ann"), std::nullopt).size(), 1u);
}

TEST(WriteCoachOutputs, UnreadableVideoLeavesEarlierOutputsAndLogsNothing) {
  TempDir dir;
  const io::AnalysisFile a = SyntheticAnalysis();
  testing::WriteTestVideo(dir.File("clip.mp4"), 60, 320, 240, 30.0);
  CoachOutputOptions options;
  options.history_db = dir.File("history.db");
  WriteCoachOutputs(a, dir.File("clip.mp4"), dir.File("out"), options);
  const std::string overlay = testing::Slurp(dir.File("out/overlay.mp4"));
  const std::string report = testing::Slurp(dir.File("out/report.html"));
  dir.Write("broken.mp4", "not a video at all");
  EXPECT_THROW(WriteCoachOutputs(a, dir.File("broken.mp4"), dir.File("out"), options), InputError);
  EXPECT_EQ(testing::Slurp(dir.File("out/overlay.mp4")), overlay);
  EXPECT_EQ(testing::Slurp(dir.File("out/report.html")), report);
  for (const auto& e : std::filesystem::directory_iterator(dir.File("out"))) {
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  EXPECT_EQ(HistoryDb(dir.File("history.db")).Sessions(std::nullopt).size(), 1u);
}

TEST(WriteCoachOutputs, WithoutOverlayWritesTheRest) {
  TempDir dir;
  CoachOutputOptions options;
  options.write_overlay = false;
  const CoachOutputSummary summary =
      WriteCoachOutputs(SyntheticAnalysis(), dir.File("none.mp4"), dir.File("out"), options);
  EXPECT_EQ(summary.files.size(), 4u);
  EXPECT_FALSE(std::filesystem::exists(dir.File("out/overlay.mp4")));
  EXPECT_TRUE(std::filesystem::exists(dir.File("out/report.html")));
  EXPECT_FALSE(summary.session_id.has_value());
}

TEST(WriteCoachOutputs, MissingCameraPoseIsInputError) {
  TempDir dir;
  io::AnalysisFile a = SyntheticAnalysis();
  a.camera.pose.reset();
  testing::WriteTestVideo(dir.File("clip.mp4"), 5, 320, 240, 30.0);
  EXPECT_THROW(WriteCoachOutputs(a, dir.File("clip.mp4"), dir.File("out"), {}), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.File("out/overlay.mp4")));
}

}  // namespace
}  // namespace takeoff::report
