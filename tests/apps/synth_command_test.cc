// End-to-end tests of `takeoff synth`: bad flags get exit 2 and one line on
// stderr naming the flag; a good run writes the clip and its truth.

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/testing/takeoff_program.h"

namespace takeoff {
namespace {

using testing::Lines;
using testing::ProgramRun;
using testing::Quote;
using testing::RunTakeoff;
using testing::TempDir;

void ExpectUsageError(const ProgramRun& run, const std::string& flag) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find(flag), std::string::npos) << run.err;
}

TEST(TakeoffSynth, NegativeAthleteHeightIsUsageError) {
  TempDir dir;
  const ProgramRun run = RunTakeoff(
      dir, "synth --skill tuck_jump --athlete-height -1.7 --out " + Quote(dir.File("clip")));
  ExpectUsageError(run, "--athlete-height");
  EXPECT_FALSE(std::filesystem::exists(dir.File("clip/truth.json")));
}

TEST(TakeoffSynth, NonNumericAthleteHeightIsUsageError) {
  TempDir dir;
  ExpectUsageError(RunTakeoff(dir, "synth --skill tuck_jump --athlete-height tall --out " +
                                       Quote(dir.File("clip"))),
                   "--athlete-height");
}

TEST(TakeoffSynth, AbsurdAthleteHeightIsUsageError) {
  TempDir dir;
  ExpectUsageError(RunTakeoff(dir, "synth --skill tuck_jump --athlete-height 7 --out " +
                                       Quote(dir.File("clip"))),
                   "athlete_height_m");
}

TEST(TakeoffSynth, UnknownSkillSizeAndViewAreUsageErrors) {
  TempDir dir;
  const std::string out = " --out " + Quote(dir.File("clip"));
  ExpectUsageError(RunTakeoff(dir, "synth --skill moonwalk" + out), "--skill");
  ExpectUsageError(RunTakeoff(dir, "synth --skill tuck_jump --size 320by240" + out), "--size");
  ExpectUsageError(RunTakeoff(dir, "synth --skill tuck_jump --view above" + out), "--view");
  ExpectUsageError(RunTakeoff(dir, "synth --skill tuck_jump --sex other" + out), "--sex");
  ExpectUsageError(RunTakeoff(dir, "synth" + out), "--skill");
}

TEST(TakeoffSynth, MissingBvhIsBadInput) {
  TempDir dir;
  const ProgramRun run = RunTakeoff(
      dir, "synth --bvh " + Quote(dir.File("none.bvh")) + " --out " + Quote(dir.File("clip")));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("none.bvh"), std::string::npos) << run.err;
}

TEST(TakeoffSynth, WritesAClipThatInfoReads) {
  TempDir dir;
  const ProgramRun synth = RunTakeoff(
      dir, "--quiet synth --skill straight_jump --seed 4 --blur-samples 1 --no-masks --out " +
               Quote(dir.File("clip")));
  ASSERT_EQ(synth.exit_code, 0) << synth.err;
  EXPECT_TRUE(std::filesystem::exists(dir.File("clip/truth.json")));
  EXPECT_TRUE(std::filesystem::exists(dir.File("clip/camera.json")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("clip/masks")));
  const ProgramRun info = RunTakeoff(dir, "--quiet info " + Quote(dir.File("clip/clip.mp4")));
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("320x240"), std::string::npos) << info.out;
}

}  // namespace
}  // namespace takeoff
