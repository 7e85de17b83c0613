// End-to-end tests of the `takeoff` program: exit codes, and exactly one
// line on stderr that names the file and the problem.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "takeoff/io/video_sink.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff {
namespace {

using testing::TempDir;

using testing::ProgramRun;
using testing::Quote;
using testing::Slurp;

// Runs `takeoff <args>`.
ProgramRun Takeoff(const TempDir& dir, const std::string& args) { return testing::RunTakeoff(dir, args); }

std::string MakeClip(const TempDir& dir, const std::string& name, int frames, bool noise) {
  io::VideoSink sink(dir.File(name), 64, 48, 30.0);
  cv::Mat image(48, 64, CV_8UC3);
  for (int k = 0; k < frames; ++k) {
    if (noise) {
      cv::randu(image, 0, 256);
    } else {
      image.setTo(cv::Scalar(10 * k, 100, 200));
    }
    sink.Write(image);
  }
  sink.Close();
  return dir.File(name);
}

// The tests' expectation for a bad input: exit 3 and one line naming it.
void ExpectBadInput(const ProgramRun& run, const std::string& line) {
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_EQ(run.err, "takeoff: " + line + "\n");
}

TEST(TakeoffInfo, PrintsPropertiesOfGoodClip) {
  TempDir dir;
  const std::string clip = MakeClip(dir, "clip.mp4", 12, false);
  const ProgramRun run = Takeoff(dir, "info " + Quote(clip));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  EXPECT_NE(run.out.find("frames:   12\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("fps:      30.000\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("size:     64x48\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("duration: 0.400 s\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("codec:    h264 (avc1)\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("readable: yes\n"), std::string::npos) << run.out;
}

TEST(TakeoffInfo, MissingFile) {
  TempDir dir;
  ExpectBadInput(Takeoff(dir, "info " + Quote(dir.File("none.mp4"))),
                 "cannot open video '" + dir.File("none.mp4") + "': no such file");
}

TEST(TakeoffInfo, DirectoryInsteadOfFile) {
  TempDir dir;
  std::filesystem::create_directory(dir.File("clip.mp4"));
  ExpectBadInput(Takeoff(dir, "info " + Quote(dir.File("clip.mp4"))),
                 "cannot open video '" + dir.File("clip.mp4") + "': is a directory with no images");
}

TEST(TakeoffInfo, EmptyFile) {
  TempDir dir;
  dir.Write("empty.mp4", "");
  ExpectBadInput(Takeoff(dir, "info " + Quote(dir.File("empty.mp4"))),
                 "cannot open video '" + dir.File("empty.mp4") + "': is empty");
}

TEST(TakeoffInfo, TextFileNamedMp4) {
  TempDir dir;
  dir.Write("notes.mp4", "These are my training notes, not a video.\n");
  ExpectBadInput(Takeoff(dir, "info " + Quote(dir.File("notes.mp4"))),
                 "cannot open video '" + dir.File("notes.mp4") + "': not a video FFmpeg can decode");
}

TEST(TakeoffInfo, VideoTruncatedMidStream) {
  TempDir dir;
  const std::string bytes = Slurp(MakeClip(dir, "full.mp4", 30, true));
  const std::string cut = dir.Write("cut.mp4", bytes.substr(0, bytes.size() / 2));
  const ProgramRun run = Takeoff(dir, "info " + Quote(cut));
  EXPECT_EQ(run.exit_code, 3);
  const std::string prefix = "takeoff: video '" + cut + "' is truncated after frame ";
  EXPECT_EQ(run.err.rfind(prefix, 0), 0u) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  EXPECT_NE(run.err.find("(the header promises 30)"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("readable: no, truncated after frame "), std::string::npos) << run.out;
}

TEST(TakeoffInfo, ZeroFrameVideo) {
  TempDir dir;
  const std::string path = dir.File("zero.avi");
  const std::string make = "ffmpeg -hide_banner -loglevel quiet -f lavfi -i color=s=32x32 "
                           "-frames:v 0 -c:v mjpeg " + Quote(path);
  ASSERT_EQ(std::system(make.c_str()), 0);
  ExpectBadInput(Takeoff(dir, "info " + Quote(path)),
                 "cannot open video '" + path + "': contains no frames");
}

TEST(TakeoffInfo, ZeroFrameMp4) {
  TempDir dir;
  io::VideoSink(dir.File("zero.mp4"), 32, 32, 30.0).Close();
  const ProgramRun run = Takeoff(dir, "info " + Quote(dir.File("zero.mp4")));
  EXPECT_EQ(run.exit_code, 3);
  EXPECT_EQ(run.err.rfind("takeoff: cannot open video '" + dir.File("zero.mp4") + "': ", 0), 0u)
      << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
}

TEST(TakeoffInfo, ImageSequenceWithGap) {
  TempDir dir;
  const cv::Mat image(24, 32, CV_8UC3, cv::Scalar(1, 2, 3));
  for (const char* name : {"0001.png", "0002.png", "0004.png"}) cv::imwrite(dir.File(name), image);
  const std::string pattern = dir.File("%04d.png");
  ExpectBadInput(Takeoff(dir, "info " + Quote(pattern)),
                 "cannot open image sequence '" + pattern + "': missing frame '" +
                     dir.File("0003.png") + "' (the files run from '" + dir.File("0001.png") +
                     "' to '" + dir.File("0004.png") + "')");
}

TEST(TakeoffInfo, ImageSequenceAndFolder) {
  TempDir dir;
  std::filesystem::create_directory(dir.File("frames"));
  const cv::Mat image(24, 32, CV_8UC3, cv::Scalar(1, 2, 3));
  for (const char* name : {"0001.png", "0002.png", "0003.png"}) {
    cv::imwrite(dir.File(std::string("frames/") + name), image);
  }
  for (const std::string& spec : {dir.File("frames/%04d.png"), dir.File("frames")}) {
    const ProgramRun run = Takeoff(dir, "info --fps 25 " + Quote(spec));
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.out.find("frames:   3\n"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("fps:      25.000\n"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("size:     32x24\n"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("codec:    png images\n"), std::string::npos) << run.out;
  }
}

TEST(Takeoff, UnknownFlagIsUsageError) {
  TempDir dir;
  const ProgramRun run = Takeoff(dir, "info --no-such-flag x.mp4");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind("takeoff: ", 0), 0u) << run.err;
  EXPECT_NE(run.err.find("--no-such-flag"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
}

TEST(Takeoff, MissingVideoArgumentIsUsageError) {
  TempDir dir;
  const ProgramRun run = Takeoff(dir, "info");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
}

TEST(Takeoff, VersionAndHelpExitZero) {
  TempDir dir;
  const ProgramRun version = Takeoff(dir, "--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out.rfind("takeoff ", 0), 0u) << version.out;
  const ProgramRun help = Takeoff(dir, "--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("info"), std::string::npos) << help.out;
  const ProgramRun info_help = Takeoff(dir, "info --help");
  EXPECT_EQ(info_help.exit_code, 0);
  EXPECT_NE(info_help.out.find("--fps"), std::string::npos) << info_help.out;
}

}  // namespace
}  // namespace takeoff
