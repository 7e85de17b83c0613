// End-to-end tests of `takeoff eval`: runs the built program on files written
// to a temporary folder and checks its exit codes and outputs.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "takeoff/io/analysis_file.h"
#include "tests/eval/eval_fixture.h"

namespace takeoff::eval {
namespace {

namespace fs = std::filesystem;

class EvalCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device device;
    dir_ = fs::temp_directory_path() / ("takeoff_eval_test_" + std::to_string(device()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `takeoff eval ARGS`, output to files in dir_; returns the exit status.
  int Run(const std::string& args) {
    const std::string command = std::string(TAKEOFF_BINARY) + " eval " + args + " > " +
                                Path("stdout.txt") + " 2> " + Path("stderr.txt");
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  std::string Read(const std::string& name) const {
    std::ifstream in(Path(name));
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  void WriteText(const std::string& name, const std::string& text) const {
    fs::create_directories((dir_ / name).parent_path());
    std::ofstream(Path(name)) << text;
  }
  void WriteFile(const std::string& name, const io::AnalysisFile& file) const {
    fs::create_directories((dir_ / name).parent_path());
    io::WriteAnalysisFile(Path(name), file);
  }

  fs::path dir_;
};

TEST_F(EvalCommand, TruthAgainstItselfSucceedsAndWritesJson) {
  WriteFile("truth.json", testing::MakeTruth());
  EXPECT_EQ(Run("--truth " + Path("truth.json") + " --result " + Path("truth.json") + " --json " +
                Path("report.json")),
            0)
      << Read("stderr.txt");
  EXPECT_NE(Read("stdout.txt").find("mean"), std::string::npos);
  EXPECT_NE(Read("report.json").find("\"takeoff-eval\""), std::string::npos);
}

TEST_F(EvalCommand, MissingResultFileIsBadInput) {
  WriteFile("truth.json", testing::MakeTruth());
  EXPECT_EQ(Run("--truth " + Path("truth.json") + " --result " + Path("nope.json")), 3);
  EXPECT_NE(Read("stderr.txt").find("nope.json"), std::string::npos);
}

TEST_F(EvalCommand, MalformedJsonIsBadInput) {
  WriteFile("truth.json", testing::MakeTruth());
  WriteText("bad.json", "{\"format\": \"takeoff-analysis\", ");
  EXPECT_EQ(Run("--truth " + Path("truth.json") + " --result " + Path("bad.json")), 3);
  EXPECT_EQ(Run("--truth " + Path("bad.json") + " --result " + Path("truth.json")), 3);
}

TEST_F(EvalCommand, TruthThatIsNotTakeoffTruthIsBadInput) {
  io::AnalysisFile analysis = testing::MakeTruth();
  analysis.format = io::AnalysisFormat::kAnalysis;
  WriteFile("analysis.json", analysis);
  EXPECT_EQ(Run("--truth " + Path("analysis.json") + " --result " + Path("analysis.json")), 3);
  EXPECT_NE(Read("stderr.txt").find("takeoff-truth"), std::string::npos);
}

TEST_F(EvalCommand, BadFlagCombinationsAreUsageErrors) {
  EXPECT_EQ(Run(""), 2);
  EXPECT_EQ(Run("--truth " + Path("truth.json")), 2);
  EXPECT_EQ(Run("--truth-dir " + Path("d")), 2);
  EXPECT_EQ(Run("--truth a.json --result b.json --truth-dir d --result-dir r"), 2);
  EXPECT_EQ(Run("--truth a.json --result b.json --pck-fraction 0"), 2);
}

TEST_F(EvalCommand, FoldersMatchClipsByNameAndMissingResultIsAMiss) {
  const io::AnalysisFile truth = testing::MakeTruth();
  WriteFile("truth/a/truth.json", truth);
  WriteFile("truth/b/truth.json", truth);
  io::AnalysisFile result = truth;
  result.format = io::AnalysisFormat::kAnalysis;
  WriteFile("result/a/analysis.json", result);
  fs::create_directories(dir_ / "result" / "b");
  ASSERT_EQ(Run("--truth-dir " + Path("truth") + " --result-dir " + Path("result") + " --json " +
                Path("report.json")),
            0)
      << Read("stderr.txt");
  const std::string out = Read("stdout.txt");
  EXPECT_NE(out.find("b (no result)"), std::string::npos) << out;
  EXPECT_NE(Read("report.json").find("\"result_present\": false"), std::string::npos);
}

TEST_F(EvalCommand, MissingTruthFolderIsBadInput) {
  fs::create_directories(dir_ / "result");
  EXPECT_EQ(Run("--truth-dir " + Path("nothing") + " --result-dir " + Path("result")), 3);
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(Run("--truth-dir " + Path("empty") + " --result-dir " + Path("result")), 3);
}

}  // namespace
}  // namespace takeoff::eval
