// End-to-end tests of `takeoff analyze` on clips made on the fly with
// `takeoff synth`: a straight jump is tracked, an empty scene is a clear
// error with no output, bad flags are usage errors.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "takeoff/io/analysis_file.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff {
namespace {

using testing::Lines;
using testing::ProgramRun;
using testing::Quote;
using testing::TempDir;

ProgramRun Takeoff(const TempDir& dir, const std::string& args) { return testing::RunTakeoff(dir, args); }

// Mean 2D keypoint error over the frames tracked in `result`, and their share of the truth's.
struct Accuracy {
  double error_2d_px = 0;
  double fraction_tracked = 0;
};
Accuracy Compare(const io::AnalysisFile& truth, const io::AnalysisFile& result,
                 int64_t last_frame = INT64_MAX) {
  std::map<int64_t, const io::FrameRecord*> by_frame;
  for (const io::FrameRecord& f : result.frames) by_frame[f.frame] = &f;
  double sum = 0;
  int tracked = 0, frames = 0;
  for (const io::FrameRecord& t : truth.frames) {
    if (!t.keypoints_2d || t.frame > last_frame) continue;
    ++frames;
    const auto it = by_frame.find(t.frame);
    if (it == by_frame.end() || it->second->status != io::FrameStatus::kTracked || !it->second->keypoints_2d) continue;
    ++tracked;
    for (int i = 0; i < kNumKeypoints; ++i) sum += ((*t.keypoints_2d)[i] - (*it->second->keypoints_2d)[i]).norm();
  }
  Accuracy a;
  a.fraction_tracked = frames > 0 ? static_cast<double>(tracked) / frames : 0;
  a.error_2d_px = tracked > 0 ? sum / (tracked * kNumKeypoints) : INFINITY;
  return a;
}

TEST(AnalyzeCommand, TracksAStraightJump) {
  TempDir dir;
  const std::string clip = dir.File("clip");
  ProgramRun run = Takeoff(dir, "--quiet synth --skill straight_jump --seed 77 --no-masks --out " + Quote(clip));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  run = Takeoff(dir, "--quiet analyze " + Quote(clip + "/clip.mp4") + " --camera " +
                         Quote(clip + "/camera.json") + " --out " + Quote(dir.File("out")) +
                         " --db " + Quote(dir.File("history.db")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // The coach's outputs come with the analysis.
  for (const char* name : {"overlay.mp4", "report.html", "frames.csv", "keypoints.trc", "skeleton.bvh"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.File(std::string("out/") + name))) << name;
  }
  EXPECT_TRUE(std::filesystem::exists(dir.File("history.db")));
  const io::AnalysisFile truth = io::ReadAnalysisFile(clip + "/truth.json");
  const io::AnalysisFile result = io::ReadAnalysisFile(dir.File("out/analysis.json"));
  EXPECT_EQ(result.format, io::AnalysisFormat::kAnalysis);
  EXPECT_EQ(result.frames.size(), truth.frames.size());
  const Accuracy accuracy = Compare(truth, result);
  EXPECT_GE(accuracy.fraction_tracked, 0.98);
  // With the learned cue (the default when its model is installed, as the
  // README's set-up does) the whole jump is under the 5 px floor:
  // 3.9 px here (20-30 px without the cue, the body turning over in flight).
  EXPECT_LT(Compare(truth, result, 19).error_2d_px, 5.0);
  EXPECT_LT(accuracy.error_2d_px, 5.0);
  // Every tracked frame carries the pose fields; no other frame does.
  for (const io::FrameRecord& f : result.frames) {
    const bool tracked = f.status == io::FrameStatus::kTracked;
    EXPECT_EQ(f.keypoints_3d.has_value(), tracked) << f.frame;
    EXPECT_EQ(f.com.has_value(), tracked) << f.frame;
  }
}

TEST(AnalyzeCommand, AnEmptySceneIsAClearErrorAndWritesNothing) {
  TempDir dir;
  std::filesystem::create_directories(dir.File("frames"));
  cv::Mat room(240, 320, CV_8UC3);
  cv::randu(room, 60, 200);
  cv::Mat frame;
  cv::RNG rng(5);
  for (int k = 0; k < 12; ++k) {
    cv::Mat noise(room.size(), CV_8UC3);
    rng.fill(noise, cv::RNG::NORMAL, 0, 2);
    cv::add(room, noise, frame);
    char name[32];
    std::snprintf(name, sizeof(name), "/%04d.png", k);
    cv::imwrite(dir.File("frames") + name, frame);
  }
  const ProgramRun run = Takeoff(dir, "--quiet analyze " + Quote(dir.File("frames/%04d.png")) +
                                          " --out " + Quote(dir.File("out")) + " --no-history");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("no athlete"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("out/analysis.json")));
}

TEST(AnalyzeCommand, BadFlagsAreUsageErrors) {
  TempDir dir;
  for (const char* flags : {"--athlete-height -1", "--athlete-height abc", "--particles 2",
                                   "--sex robot", "--threads -3", "--cue bogus", "--cue-weight -1", "--region-weight -0.1",
                                   "--region-weight 11", "--region-weight abc", "--face-weight -1",
                                   "--cue movenet-lightning --keypoints-file k.json"}) {
    const ProgramRun run = Takeoff(dir, "analyze x.mp4 --out " + Quote(dir.File("out")) + " " + std::string(flags));
    EXPECT_EQ(run.exit_code, 2) << flags << ": " << run.err;
    EXPECT_EQ(Lines(run.err), 1) << flags << ": " << run.err;
  }
}

TEST(AnalyzeCommand, AMissingKeypointsFileIsBadInput) {
  TempDir dir;
  const ProgramRun run = Takeoff(dir, "analyze x.mp4 --out " + Quote(dir.File("out")) + " --keypoints-file " +
                                          Quote(dir.File("none.json")));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("none.json"), std::string::npos) << run.err;
}

TEST(AnalyzeCommand, AMissingVideoIsBadInput) {
  TempDir dir;
  const ProgramRun run = Takeoff(dir, "analyze " + Quote(dir.File("none.mp4")) + " --out " + Quote(dir.File("out")));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("none.mp4"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace takeoff
