// End-to-end tests of `takeoff live` on a synthetic clip made on the fly: the
// clip is preceded by a second of the empty scene (a live camera learns the
// background from its first frames, while the athlete keeps out of the
// picture), replayed headless; the jump is announced with its height, logged
// to the history, and the latency is printed. A missing camera, a missing
// video and bad flags fail with one line and their exit code.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>
#include <string>
#include <vector>

#include "takeoff/io/analysis_file.h"
#include "takeoff/io/video_source.h"
#include "takeoff/report/history.h"
#include "takeoff/vision/background.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff {
namespace {

using testing::Lines;
using testing::ProgramRun;
using testing::Quote;
using testing::RunTakeoff;
using testing::TempDir;

// A synthetic clip as a live camera sees it: `empty_frames` of the empty
// scene (with sensor noise), then the clip. Writes dir/live/NNNN.png and
// returns the clip's truth (frames as in clip.mp4, i.e. `empty_frames` less
// than in the sequence).
struct LiveClip {
  std::string frames;  // image sequence spec
  std::string clip;    // the synthetic clip's folder
  io::AnalysisFile truth;
  int empty_frames = 0;
};

LiveClip MakeLiveClip(const TempDir& dir, const std::string& skill, int seed, int empty_frames) {
  LiveClip live;
  live.clip = dir.File("clip");
  live.empty_frames = empty_frames;
  const ProgramRun synth =
      RunTakeoff(dir, "-q synth --skill " + skill + " --seed " + std::to_string(seed) +
                          " --no-masks --out " + Quote(live.clip));
  EXPECT_EQ(synth.exit_code, 0) << synth.err;
  live.truth = io::ReadAnalysisFile(live.clip + "/truth.json");
  // The empty scene: the background learned from the whole clip (what
  // `takeoff analyze` sees), as a camera would have filmed it before the athlete came in.
  std::vector<cv::Mat> frames;
  vision::BackgroundLearner learner;
  {
    std::unique_ptr<io::VideoSource> video = io::OpenVideo(live.clip + "/clip.mp4");
    cv::Mat image;
    while (video->Read(&image, nullptr)) {
      learner.Add(image);
      frames.push_back(image.clone());
    }
  }
  cv::Mat empty;
  learner.Learn().mean().convertTo(empty, CV_8UC3);
  std::filesystem::create_directories(dir.File("live"));
  cv::RNG rng(static_cast<uint64_t>(seed));
  int k = 0;
  char name[32];
  for (; k < empty_frames; ++k) {
    cv::Mat noise(empty.size(), CV_16SC3), frame;
    rng.fill(noise, cv::RNG::NORMAL, 0, 2.0);
    cv::Mat wide;
    empty.convertTo(wide, CV_16SC3);
    cv::Mat sum = wide + noise;
    sum.convertTo(frame, CV_8UC3);
    std::snprintf(name, sizeof(name), "/%04d.png", k);
    cv::imwrite(dir.File("live") + name, frame);
  }
  for (const cv::Mat& frame : frames) {
    std::snprintf(name, sizeof(name), "/%04d.png", k++);
    cv::imwrite(dir.File("live") + name, frame);
  }
  live.frames = dir.File("live") + "/%04d.png";
  return live;
}

// The announced jumps: number, height (m) and take-off angle (degrees) of each "jump N: ..." line.
struct Announced {
  int number = 0;
  double height_m = 0;
  double angle_deg = 0;
  long long takeoff_frame = 0;
  double told_after_landing_s = 0;  // stream time from the landing to the announcement
};
std::vector<Announced> AnnouncedJumps(const std::string& out) {
  std::vector<Announced> jumps;
  const std::regex line(
      R"(jump (\d+): [a-z_]+, height (-?[0-9.]+) m, take-off (-?[0-9]+)\S*, .*frame (\d+); told ([0-9.]+) s after landing\))");
  for (std::sregex_iterator it(out.begin(), out.end(), line), end; it != end; ++it) {
    jumps.push_back({std::stoi((*it)[1]), std::stod((*it)[2]), std::stod((*it)[3]),
                     std::stoll((*it)[4]), std::stod((*it)[5])});
  }
  return jumps;
}

// The latency line's median and p95, milliseconds; false when missing.
bool LatencyOf(const std::string& out, double* median_ms, double* p95_ms) {
  const std::regex latency(R"(latency frame to overlay: median ([0-9.]+) ms, p95 ([0-9.]+) ms)");
  std::smatch match;
  if (!std::regex_search(out, match, latency)) return false;
  *median_ms = std::stod(match[1]);
  *p95_ms = std::stod(match[2]);
  return true;
}

int64_t FramesOf(const std::string& video) {
  return io::OpenVideo(video)->properties().frame_count;
}

// The live path apart from the tracker: the truth poses stand in for it, so
// the jump announced from the window must be the truth's jump, and what is
// logged must be what was announced.
TEST(LiveCommand, AnnouncesAndLogsTheJumpOfGivenPoses) {
  TempDir dir;
  const std::string clip = dir.File("clip");
  ASSERT_EQ(
      RunTakeoff(dir, "-q synth --skill straight_jump --seed 77 --no-masks --out " + Quote(clip))
          .exit_code,
      0);
  const io::AnalysisFile truth = io::ReadAnalysisFile(clip + "/truth.json");
  ASSERT_EQ(truth.jumps.size(), 1u);
  const std::string db = dir.File("history.db");
  const ProgramRun run =
      RunTakeoff(dir, "live --video " + Quote(clip + "/clip.mp4") + " --poses " +
                          Quote(clip + "/truth.json") + " --no-window --db " + Quote(db) +
                          " --athlete-name Ann --out " + Quote(dir.File("out")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::vector<Announced> jumps = AnnouncedJumps(run.out);
  ASSERT_EQ(jumps.size(), 1u) << run.out;
  EXPECT_EQ(jumps[0].number, 1);
  EXPECT_NE(run.out.find("jump 1: straight_jump,"), std::string::npos) << run.out;
  EXPECT_NEAR(jumps[0].takeoff_frame, truth.jumps[0].takeoff_frame, 1) << run.out;
  // biomech from the truth poses: mean errors 1.8 cm and 1.3 degrees over the dev set (README).
  EXPECT_NEAR(jumps[0].height_m, truth.jumps[0].height_m, 0.03) << run.out;
  EXPECT_NEAR(jumps[0].angle_deg, truth.jumps[0].takeoff_angle_deg, 2.0) << run.out;
  // As it lands, not at the end of the clip: once 0.5 s have passed after the
  // landing, at the next analysis of the window (every 0.25 s).
  EXPECT_GE(jumps[0].told_after_landing_s, 0.5 - 1e-9) << run.out;
  EXPECT_LE(jumps[0].told_after_landing_s, 0.5 + 0.25 + 0.04) << run.out;
  EXPECT_LT(jumps[0].takeoff_frame + 1.5 * truth.video.fps,
            static_cast<double>(truth.frames.size()))
      << "the clip ends too soon after the jump to tell an announcement on landing from one at the "
         "end";
  // Logged once, as announced.
  const report::HistoryDb history(db, report::HistoryDb::Mode::kExisting);
  const std::vector<report::HistoryJump> logged = history.Jumps(std::string("Ann"), std::nullopt);
  ASSERT_EQ(logged.size(), 1u);
  EXPECT_NEAR(logged[0].jump.height_m, jumps[0].height_m, 0.006);
  EXPECT_EQ(logged[0].jump.skill, io::Skill::kStraightJump);
  double median_ms = 0, p95_ms = 0;
  ASSERT_TRUE(LatencyOf(run.out, &median_ms, &p95_ms)) << run.out;
  EXPECT_GT(median_ms, 0.0);
  EXPECT_GE(p95_ms, median_ms);
  EXPECT_EQ(FramesOf(dir.File("out/live_overlay.mp4")), static_cast<int64_t>(truth.frames.size()));
}

// The whole live path: background learned from the first second, tracker,
// window analysis. The tracker's own accuracy is far from its floors
// (README, Figures: the heights it gives are off by up to metres), so this
// test asks what live itself owes: the athlete tracked through the clip,
// every frame drawn, each announced jump logged, the latency printed.
TEST(LiveCommand, TracksAClipHeadlessAfterLearningTheEmptyScene) {
  TempDir dir;
  const LiveClip live = MakeLiveClip(dir, "straight_jump", 1, 30);
  const std::string db = dir.File("history.db");
  const ProgramRun run =
      RunTakeoff(dir, "live --video " + Quote(live.frames) + " --no-window --camera-file " +
                          Quote(live.clip + "/camera.json") + " --db " + Quote(db) +
                          " --athlete-name Ann --out " + Quote(dir.File("out")));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const int64_t frames = static_cast<int64_t>(live.truth.frames.size()) + live.empty_frames;
  // "N frames (30 learning the scene), T tracked, L lost, J jump(s)"
  const std::regex summary(
      R"((\d+) frames \((\d+) learning the scene\), (\d+) tracked, (\d+) lost)");
  std::smatch match;
  ASSERT_TRUE(std::regex_search(run.err, match, summary)) << run.err;
  EXPECT_EQ(std::stoll(match[1]), frames);
  EXPECT_EQ(std::stoll(match[2]), live.empty_frames);
  EXPECT_GE(std::stoll(match[3]),
            static_cast<long long>(0.9 * static_cast<double>(live.truth.frames.size())))
      << run.err;
  const std::vector<Announced> jumps = AnnouncedJumps(run.out);
  for (const Announced& jump : jumps) EXPECT_GE(jump.takeoff_frame, live.empty_frames) << run.out;
  EXPECT_EQ(report::HistoryDb(db).Jumps(std::string("Ann"), std::nullopt).size(), jumps.size());
  double median_ms = 0, p95_ms = 0;
  ASSERT_TRUE(LatencyOf(run.out, &median_ms, &p95_ms)) << run.out;
  EXPECT_GT(median_ms, 0.0);
  EXPECT_GE(p95_ms, median_ms);
  EXPECT_EQ(FramesOf(dir.File("out/live_overlay.mp4")), frames);
}

// A virtual X server (Debian's xvfb) on a display of its own; stopped with the object.
class VirtualDisplay {
 public:
  VirtualDisplay() {
    if (std::system("command -v Xvfb >/dev/null 2>&1") != 0) return;
    const int number = 120 + static_cast<int>(getpid() % 200);
    const std::string name = ":" + std::to_string(number);
    pid_ = fork();
    if (pid_ == 0) {
      freopen("/dev/null", "w", stdout);
      freopen("/dev/null", "w", stderr);
      execlp("Xvfb", "Xvfb", name.c_str(), "-screen", "0", "1280x800x24", "-nolisten", "tcp",
             static_cast<char*>(nullptr));
      _exit(127);
    }
    const std::string socket = "/tmp/.X11-unix/X" + std::to_string(number);
    for (int i = 0; i < 500 && !std::filesystem::exists(socket); ++i) usleep(10000);
    if (std::filesystem::exists(socket)) name_ = name;
  }
  ~VirtualDisplay() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  VirtualDisplay(const VirtualDisplay&) = delete;
  VirtualDisplay& operator=(const VirtualDisplay&) = delete;
  // The DISPLAY value, "" when no server runs.
  const std::string& name() const { return name_; }

 private:
  pid_t pid_ = -1;
  std::string name_;
};

// RunTakeoff with DISPLAY set to `display` (and no Wayland display).
ProgramRun RunWithDisplay(const TempDir& dir, const std::string& display, const std::string& args) {
  const std::string command = "env -u WAYLAND_DISPLAY DISPLAY=" + display + " '" + TAKEOFF_BINARY +
                              "' " + args + " >'" + dir.File("stdout") + "' 2>'" +
                              dir.File("stderr") + "' </dev/null";
  const int status = std::system(command.c_str());
  ProgramRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = testing::Slurp(dir.File("stdout"));
  run.err = testing::Slurp(dir.File("stderr"));
  return run;
}

// With a display the overlay goes to a window (OpenCV's), replayed at the
// clip's own frame rate; without one (or with a display that cannot be
// reached) the session runs headless and says so on one line.
TEST(LiveCommand, ShowsAWindowWhenThereIsADisplayAndRunsHeadlessWhenNot) {
  TempDir dir;
  const std::string clip = dir.File("clip");
  ASSERT_EQ(RunTakeoff(dir, "-q synth --skill tuck_jump --seed 4 --no-masks --out " + Quote(clip))
                .exit_code,
            0);
  const std::string args = "live --video " + Quote(clip + "/clip.mp4") + " --poses " +
                           Quote(clip + "/truth.json") + " --realtime --no-history";
  const ProgramRun unreachable = RunWithDisplay(dir, ":999", args);
  EXPECT_EQ(unreachable.exit_code, 0) << unreachable.err;
  EXPECT_NE(unreachable.err.find("no display; running without a window"), std::string::npos)
      << unreachable.err;
  EXPECT_NE(unreachable.out.find("jump 1: tuck_jump"), std::string::npos) << unreachable.out;

  const VirtualDisplay display;
  if (display.name().empty()) GTEST_SKIP() << "no Xvfb (Debian's xvfb) to give a display";
  const auto start = std::chrono::steady_clock::now();
  const ProgramRun shown = RunWithDisplay(dir, display.name(), args);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_EQ(shown.err.find("without a window"), std::string::npos) << shown.err;
  EXPECT_NE(shown.out.find("jump 1: tuck_jump"), std::string::npos) << shown.out;
  // --realtime: no faster than the clip's own duration.
  const io::AnalysisFile truth = io::ReadAnalysisFile(clip + "/truth.json");
  EXPECT_GE(wall_s, (static_cast<double>(truth.frames.size()) - 1) / truth.video.fps);
}

TEST(LiveCommand, AMissingCameraIsOneLineAndBadInput) {
  TempDir dir;
  const ProgramRun run = RunTakeoff(dir, "live --camera 99 --no-window --no-history");
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("camera 99"), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

TEST(LiveCommand, AMissingVideoIsOneLineAndBadInput) {
  TempDir dir;
  const ProgramRun run = RunTakeoff(dir, "live --video " + Quote(dir.File("none.mp4")) +
                                             " --no-window --db " + Quote(dir.File("h.db")));
  EXPECT_EQ(run.exit_code, 3) << run.err;
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("none.mp4"), std::string::npos) << run.err;
}

TEST(LiveCommand, BadFlagsAreUsageErrors) {
  TempDir dir;
  for (const char* flags :
       {"", "--camera 0 --video x.mp4", "--video x.mp4 --learn-s 0", "--video x.mp4 --sex robot", "--video x.mp4 --cue bogus",
        "--video x.mp4 --particles 2", "--camera -1", "--video x.mp4 --bogus",
        "--camera 0 --learn-whole-video", "--video x.mp4 --learn-whole-video --background e.png"}) {
    const ProgramRun run = RunTakeoff(dir, "live --no-window --no-history " + std::string(flags));
    EXPECT_EQ(run.exit_code, 2) << flags << ": " << run.err;
    EXPECT_EQ(Lines(run.err), 1) << flags << ": " << run.err;
  }
}

}  // namespace
}  // namespace takeoff
