// Killing `takeoff analyze` mid-run (SIGKILL, no chance to clean up) leaves
// the history database and every earlier output as they were, and no
// half-written analysis.json: once while it tracks (nothing written yet) and
// once while it writes the overlay (its analysis.json already committed).
// Modelled on tests/apps/report_command_test.cc's kill test for `takeoff report`.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/report/history.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff {
namespace {

using testing::ProgramRun;
using testing::Quote;
using testing::RunTakeoff;
using testing::Slurp;
using testing::TempDir;

// Starts `takeoff -q analyze VIDEO --camera CAMERA --out OUT --db DB`, waits
// until `ready()` (polled every millisecond) or the run ends, then SIGKILLs
// it. Returns true when it was killed (false: it ended first).
bool KillAnalyzeWhen(const std::string& clip, const std::string& out, const std::string& db,
                     const std::function<bool()>& ready) {
  const pid_t pid = fork();
  if (pid < 0) return false;
  if (pid == 0) {
    const std::string video = clip + "/clip.mp4", camera = clip + "/camera.json";
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(TAKEOFF_BINARY, TAKEOFF_BINARY, "-q", "analyze", video.c_str(), "--camera",
          camera.c_str(), "--out", out.c_str(), "--db", db.c_str(), "--athlete-name", "Ann",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(240);
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) return false;  // ended on its own
    if (ready()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
}

bool HasEntryStartingWith(const std::string& dir, const std::string& prefix) {
  std::error_code error;
  for (const auto& e : std::filesystem::directory_iterator(dir, error)) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) return true;
  }
  return false;
}

// The analysis.json in `dir` is absent, or complete and valid.
void ExpectNoHalfWrittenAnalysis(const std::string& dir) {
  const std::string path = dir + "/analysis.json";
  if (!std::filesystem::exists(path)) return;
  try {
    const io::AnalysisFile analysis = io::ReadAnalysisFile(path);
    EXPECT_FALSE(analysis.frames.empty()) << path;
  } catch (const Error& e) {
    ADD_FAILURE() << "half-written " << path << ": " << e.what();
  }
}

TEST(AnalyzeCommand, KillMidRunLeavesDatabaseAndEarlierOutputsIntact) {
  TempDir dir;
  const std::string clip = dir.File("clip");
  ASSERT_EQ(RunTakeoff(dir, "-q synth --skill tuck_jump --seed 4 --no-masks --out " + Quote(clip))
                .exit_code,
            0);
  const std::string db = dir.File("history.db");
  const std::string earlier = dir.File("earlier");
  const ProgramRun first = RunTakeoff(
      dir, "-q analyze " + Quote(clip + "/clip.mp4") + " --camera " + Quote(clip + "/camera.json") +
               " --out " + Quote(earlier) + " --db " + Quote(db) + " --athlete-name Ann");
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const std::string analysis = Slurp(earlier + "/analysis.json");
  const std::string report = Slurp(earlier + "/report.html");
  const std::string overlay = Slurp(earlier + "/overlay.mp4");
  ASSERT_FALSE(analysis.empty());
  ASSERT_FALSE(report.empty());
  ASSERT_FALSE(overlay.empty());
  const auto expect_intact = [&](const std::string& when) {
    SCOPED_TRACE(when);
    EXPECT_EQ(Slurp(earlier + "/analysis.json"), analysis);
    EXPECT_EQ(Slurp(earlier + "/report.html"), report);
    EXPECT_EQ(Slurp(earlier + "/overlay.mp4"), overlay);
    // The database opens (a takeoff history, schema checked) and holds exactly the first analysis.
    const report::HistoryDb history(db, report::HistoryDb::Mode::kExisting);
    ASSERT_EQ(history.Sessions(std::nullopt).size(), 1u);
    EXPECT_EQ(history.Sessions(std::nullopt)[0].clip, clip + "/clip.mp4");
    const ProgramRun listed = RunTakeoff(dir, "history --athlete Ann --db " + Quote(db));
    EXPECT_EQ(listed.exit_code, 0) << listed.err;
  };

  // 1. While it learns the background or tracks: nothing of the new run is written yet.
  const std::string tracking = dir.File("killed-tracking");
  const auto started = std::chrono::steady_clock::now();
  ASSERT_TRUE(KillAnalyzeWhen(clip, tracking, db, [&] {
    return std::filesystem::is_directory(tracking) &&
           std::chrono::steady_clock::now() - started > std::chrono::milliseconds(400);
  })) << "analyze ended before it was killed";
  ExpectNoHalfWrittenAnalysis(tracking);
  expect_intact("killed while tracking");

  // 2. While it writes the overlay: the new analysis.json is committed, whole.
  const std::string writing = dir.File("killed-writing");
  ASSERT_TRUE(KillAnalyzeWhen(clip, writing, db, [&] {
    return HasEntryStartingWith(writing, ".overlay.mp4.tmp-");
  })) << "analyze ended before it began writing the overlay";
  ExpectNoHalfWrittenAnalysis(writing);
  EXPECT_FALSE(std::filesystem::exists(writing + "/overlay.mp4"));
  EXPECT_FALSE(std::filesystem::exists(writing + "/report.html"));
  expect_intact("killed while writing the overlay");

  // And the database takes the next analysis.
  const ProgramRun next = RunTakeoff(
      dir, "-q analyze " + Quote(clip + "/clip.mp4") + " --camera " + Quote(clip + "/camera.json") +
               " --out " + Quote(writing) + " --db " + Quote(db) + " --athlete-name Ann");
  ASSERT_EQ(next.exit_code, 0) << next.err;
  EXPECT_EQ(report::HistoryDb(db).Sessions(std::nullopt).size(), 2u);
}

}  // namespace
}  // namespace takeoff
