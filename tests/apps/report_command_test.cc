// End-to-end tests of `takeoff report` and `takeoff history`: a synthetic
// clip's poses through biomech and report write every coach output; two
// analyses of one athlete show in history in date order; SIGKILL while the
// overlay is being written leaves the database and earlier outputs intact.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "takeoff/report/history.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff {
namespace {

using testing::Lines;
using testing::ProgramRun;
using testing::Quote;
using testing::RunTakeoff;
using testing::Slurp;
using testing::TempDir;

// A synthetic clip (clip.mp4, truth.json) and its analysis (analysis.json) in dir/name.
std::string MakeAnalysedClip(const TempDir& dir, const std::string& name, const std::string& skill,
                             int seed) {
  const std::string clip = dir.File(name);
  const ProgramRun synth =
      RunTakeoff(dir, "-q synth --skill " + skill + " --seed " + std::to_string(seed) +
                          " --size 320x240 --no-masks --out " + Quote(clip));
  EXPECT_EQ(synth.exit_code, 0) << synth.err;
  const ProgramRun biomech = RunTakeoff(dir, "-q biomech --poses " + Quote(clip + "/truth.json") +
                                                 " --out " + Quote(clip + "/analysis.json"));
  EXPECT_EQ(biomech.exit_code, 0) << biomech.err;
  return clip;
}

std::string ReportArgs(const std::string& clip, const std::string& out, const std::string& db,
                       const std::string& athlete, const std::string& date) {
  return "-q report --analysis " + Quote(clip + "/analysis.json") + " --video " +
         Quote(clip + "/clip.mp4") + " --out " + Quote(out) + " --db " + Quote(db) +
         " --athlete-name " + Quote(athlete) + " --date " + date;
}

TEST(TakeoffReport, WritesEveryCoachOutputOfASyntheticClip) {
  TempDir dir;
  const std::string clip = MakeAnalysedClip(dir, "clip", "tuck_jump", 4);
  const ProgramRun run =
      RunTakeoff(dir, ReportArgs(clip, dir.File("out"), dir.File("h.db"), "Ann", "2026-01-02"));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* name :
       {"overlay.mp4", "report.html", "frames.csv", "keypoints.trc", "skeleton.bvh"}) {
    ASSERT_TRUE(std::filesystem::exists(dir.File(std::string("out/") + name))) << name;
    EXPECT_GT(std::filesystem::file_size(dir.File(std::string("out/") + name)), 1000u) << name;
  }
  const std::string html = Slurp(dir.File("out/report.html"));
  EXPECT_NE(html.find("<section class=\"jump-card\""), std::string::npos);
  EXPECT_NE(html.find("tuck jump"), std::string::npos);
  const ProgramRun history = RunTakeoff(dir, "history --db " + Quote(dir.File("h.db")));
  EXPECT_EQ(history.exit_code, 0) << history.err;
  EXPECT_EQ(Lines(history.out), 2) << history.out;
  EXPECT_NE(history.out.find("tuck_jump"), std::string::npos);
}

TEST(TakeoffHistory, TwoAnalysesOfOneAthleteShowInDateOrder) {
  TempDir dir;
  const std::string a = MakeAnalysedClip(dir, "a", "straight_jump", 1);
  const std::string b = MakeAnalysedClip(dir, "b", "tuck_jump", 2);
  const std::string db = dir.File("h.db");
  // Logged in the opposite order of their dates.
  ASSERT_EQ(RunTakeoff(dir, ReportArgs(b, dir.File("out-b"), db, "Ann", "2026-02-01")).exit_code,
            0);
  ASSERT_EQ(RunTakeoff(dir, ReportArgs(a, dir.File("out-a"), db, "Ann", "2026-01-15")).exit_code,
            0);
  ASSERT_EQ(RunTakeoff(dir, ReportArgs(a, dir.File("out-c"), db, "Bob", "2026-01-01")).exit_code,
            0);
  const ProgramRun run = RunTakeoff(dir, "history --athlete Ann --db " + Quote(db) + " --html " +
                                             Quote(dir.File("progress.html")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(Lines(run.out), 3) << run.out;  // header and two jumps
  const size_t first = run.out.find("2026-01-15");
  const size_t second = run.out.find("2026-02-01");
  ASSERT_NE(first, std::string::npos) << run.out;
  ASSERT_NE(second, std::string::npos) << run.out;
  EXPECT_LT(first, second);
  EXPECT_EQ(run.out.find("Bob"), std::string::npos);
  EXPECT_NE(Slurp(dir.File("progress.html")).find("<svg"), std::string::npos);
  const ProgramRun tucks = RunTakeoff(dir, "history --skill tuck_jump --db " + Quote(db));
  EXPECT_EQ(Lines(tucks.out), 2) << tucks.out;
}

TEST(TakeoffReport, KillWhileWritingTheOverlayLeavesDatabaseAndEarlierOutputsIntact) {
  TempDir dir;
  const std::string a = MakeAnalysedClip(dir, "a", "straight_jump", 3);
  const std::string b = MakeAnalysedClip(dir, "b", "split_leap", 5);
  const std::string db = dir.File("h.db");
  const std::string out = dir.File("out");
  ASSERT_EQ(RunTakeoff(dir, ReportArgs(a, out, db, "Ann", "2026-01-01")).exit_code, 0);
  const std::string overlay = Slurp(out + "/overlay.mp4");
  const std::string report = Slurp(out + "/report.html");
  ASSERT_FALSE(overlay.empty());

  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string analysis = b + "/analysis.json", video = b + "/clip.mp4";
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execl(TAKEOFF_BINARY, TAKEOFF_BINARY, "-q", "report", "--analysis", analysis.c_str(), "--video",
          video.c_str(), "--out", out.c_str(), "--db", db.c_str(), "--athlete-name", "Ann",
          "--date", "2026-01-02", static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait until the overlay's temporary file exists: the overlay is being written.
  bool writing = false;
  int status = 0;
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!writing && std::chrono::steady_clock::now() < deadline) {
    for (const auto& e : std::filesystem::directory_iterator(out)) {
      if (e.path().filename().string().rfind(".overlay.mp4.tmp-", 0) == 0) writing = true;
    }
    if (!writing && waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (!exited) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(writing) << "the run ended before the overlay was started";
  ASSERT_TRUE(WIFSIGNALED(status));

  // Earlier outputs: the overlay and the page are the first run's, whole.
  EXPECT_EQ(Slurp(out + "/overlay.mp4"), overlay);
  EXPECT_EQ(Slurp(out + "/report.html"), report);
  // Files under their own names are complete: the second run's CSV, if it got there, has every row.
  const std::string csv = Slurp(out + "/frames.csv");
  EXPECT_EQ(csv.back(), '\n');
  // The database holds exactly the first analysis and passes SQLite's integrity check.
  const report::HistoryDb history(db, report::HistoryDb::Mode::kExisting);
  EXPECT_EQ(history.Sessions(std::nullopt).size(), 1u);
  const ProgramRun run = RunTakeoff(dir, "history --db " + Quote(db));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("straight_jump"), std::string::npos) << run.out;
  // And it takes the next analysis.
  ASSERT_EQ(RunTakeoff(dir, ReportArgs(b, out, db, "Ann", "2026-01-02")).exit_code, 0);
  EXPECT_EQ(report::HistoryDb(db).Sessions(std::nullopt).size(), 2u);
}

TEST(TakeoffReport, BadFlagsAndFilesGetOneLineAndTheirExitCode) {
  TempDir dir;
  const std::string clip = dir.File("none");
  ProgramRun run =
      RunTakeoff(dir, ReportArgs(clip, dir.File("out"), dir.File("h.db"), "Ann", "2026-13-01"));
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("--date"), std::string::npos) << run.err;
  run = RunTakeoff(dir, ReportArgs(clip, dir.File("out"), dir.File("h.db"), "Ann", "2026-01-01"));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  run = RunTakeoff(dir, "history --db " + Quote(dir.File("missing.db")));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_NE(run.err.find("no history database"), std::string::npos) << run.err;
  run = RunTakeoff(dir, "history --skill moonwalk --db " + Quote(dir.File("missing.db")));
  EXPECT_EQ(run.exit_code, 2) << run.err;
}

}  // namespace
}  // namespace takeoff
