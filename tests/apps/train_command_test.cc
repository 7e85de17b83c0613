// End-to-end tests of `takeoff train` (and of `takeoff synth --truth-only`,
// which makes its training sets): the same clips give the same model bytes,
// the model is a recognizer file, bad folders are bad input.

#include <gtest/gtest.h>

#include <filesystem>

#include "tests/testing/takeoff_program.h"

namespace takeoff {
namespace {

using testing::Lines;
using testing::ProgramRun;
using testing::Quote;
using testing::RunTakeoff;
using testing::Slurp;
using testing::TempDir;

// Three truth-only clips each of two skills below dir/clips.
void MakeClips(const TempDir& dir) {
  int n = 0;
  for (const char* skill : {"tuck_jump", "back_tuck_salto"}) {
    for (int seed = 0; seed < 3; ++seed) {
      const std::string out = dir.File("clips/" + std::to_string(n++));
      const ProgramRun run =
          RunTakeoff(dir, std::string("-q synth --truth-only --skill ") + skill + " --seed " +
                              std::to_string(500 + seed) + " --out " + Quote(out));
      ASSERT_EQ(run.exit_code, 0) << run.err;
    }
  }
}

TEST(TakeoffSynth, TruthOnlyWritesTruthAndCameraButNoPictures) {
  TempDir dir;
  const ProgramRun run =
      RunTakeoff(dir, "-q synth --truth-only --skill pike_jump --out " + Quote(dir.File("clip")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir.File("clip/truth.json")));
  EXPECT_TRUE(std::filesystem::exists(dir.File("clip/camera.json")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("clip/clip.mp4")));
  EXPECT_FALSE(std::filesystem::exists(dir.File("clip/masks")));
}

TEST(TakeoffTrain, SameClipsGiveTheSameModelBytes) {
  TempDir dir;
  MakeClips(dir);
  const std::string clips = " --clips " + Quote(dir.File("clips"));
  const ProgramRun first =
      RunTakeoff(dir, "-q train" + clips + " --out " + Quote(dir.File("a.json")));
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const ProgramRun second =
      RunTakeoff(dir, "train" + clips + " --out " + Quote(dir.File("b.json")));
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const std::string model = Slurp(dir.File("a.json"));
  EXPECT_EQ(model, Slurp(dir.File("b.json")));
  EXPECT_NE(model.find("\"format\": \"takeoff-recognizer\""), std::string::npos);
  EXPECT_NE(model.find("\"back_tuck_salto\""), std::string::npos);
  EXPECT_NE(second.err.find("6 sequences"), std::string::npos) << second.err;
}

TEST(TakeoffTrain, MissingOrEmptyFolderIsBadInput) {
  TempDir dir;
  ProgramRun run = RunTakeoff(
      dir, "train --clips " + Quote(dir.File("none")) + " --out " + Quote(dir.File("m.json")));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  std::filesystem::create_directories(dir.File("empty"));
  run = RunTakeoff(
      dir, "train --clips " + Quote(dir.File("empty")) + " --out " + Quote(dir.File("m.json")));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("truth.json"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir.File("m.json")));
}

TEST(TakeoffTrain, MissingFlagsAreUsageErrors) {
  TempDir dir;
  const ProgramRun run = RunTakeoff(dir, "train --out " + Quote(dir.File("m.json")));
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--clips"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace takeoff
