// End-to-end tests of `takeoff biomech`: exit codes, one-line errors, and a
// readable analysis for a good pose file.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/testing/takeoff_program.h"
#include "tests/pipeline/pose_file.h"

namespace takeoff {
namespace {

using testing::TempDir;

using testing::Lines;
using testing::ProgramRun;

// Runs `takeoff <args>`.
ProgramRun Takeoff(const TempDir& dir, const std::string& args) { return testing::RunTakeoff(dir, args); }

TEST(BiomechCommand, MissingFileIsBadInputWithOneLine) {
  TempDir dir;
  const ProgramRun run = Takeoff(
      dir, "biomech --poses '" + dir.File("nope.json") + "' --out '" + dir.File("a.json") + "'");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("nope.json"), std::string::npos) << run.err;
  EXPECT_FALSE(std::ifstream(dir.File("a.json")).good());
}

TEST(BiomechCommand, MalformedFileIsBadInputWithOneLine) {
  TempDir dir;
  std::ofstream(dir.File("bad.json")) << "{\"format\": \"takeoff-truth\", \"frames\": [";
  const ProgramRun run = Takeoff(
      dir, "biomech --poses '" + dir.File("bad.json") + "' --out '" + dir.File("a.json") + "'");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_FALSE(std::ifstream(dir.File("a.json")).good());
}

TEST(BiomechCommand, MissingFlagIsAUsageError) {
  TempDir dir;
  const ProgramRun run = Takeoff(dir, "biomech --poses '" + dir.File("x.json") + "'");
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
}

TEST(BiomechCommand, WritesAnAnalysisOfAPoseFile) {
  TempDir dir;
  const io::AnalysisFile poses =
      testing::PoseFileOf(testing::MakeSyntheticSeries(testing::SyntheticSeriesSpec{}));
  io::WriteAnalysisFile(dir.File("truth.json"), poses);
  const ProgramRun run = Takeoff(dir, "-q biomech --poses '" + dir.File("truth.json") +
                                          "' --out '" + dir.File("analysis.json") + "'");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const io::AnalysisFile analysis = io::ReadAnalysisFile(dir.File("analysis.json"));
  EXPECT_EQ(analysis.format, io::AnalysisFormat::kAnalysis);
  ASSERT_EQ(analysis.jumps.size(), 1u);
  EXPECT_TRUE(analysis.jumps[0].advice.has_value());
}

}  // namespace
}  // namespace takeoff
