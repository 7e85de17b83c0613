// VideoSource, VideoSink and ProbeVideo: files, image sequences, truncation.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "tests/testing/temp_dir.h"
#include "takeoff/core/error.h"
#include "takeoff/io/video_probe.h"
#include "takeoff/io/video_sink.h"
#include "takeoff/io/video_source.h"

namespace takeoff::io {
namespace {

using testing::TempDir;

// A smooth test frame whose mean brightness encodes `k`.
cv::Mat TestFrame(int width, int height, int k) {
  cv::Mat image(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(40 + 5 * k),
                                            static_cast<uchar>(2 * x % 256),
                                            static_cast<uchar>(200 - 2 * y % 200));
    }
  }
  return image;
}

// A noisy frame (compresses badly, so the bytes spread over the file).
cv::Mat NoiseFrame(int width, int height, int k) {
  cv::Mat image(height, width, CV_8UC3);
  cv::RNG rng(static_cast<uint64_t>(k + 1));
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

std::string WriteClip(const std::string& path, int frames, int width, int height, bool noise) {
  VideoSink sink(path, width, height, 25.0);
  for (int k = 0; k < frames; ++k) {
    sink.Write(noise ? NoiseFrame(width, height, k) : TestFrame(width, height, k));
  }
  sink.Close();
  return path;
}

std::string OpenError(const std::string& spec) {
  try {
    OpenVideo(spec);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VideoSink, RoundTripKeepsFramesSizeAndPixels) {
  TempDir dir;
  const std::string path = WriteClip(dir.File("clip.mp4"), 12, 64, 48, false);
  EXPECT_EQ(dir.Entries(), std::vector<std::string>{"clip.mp4"});
  const auto source = OpenVideo(path);
  EXPECT_EQ(source->properties().width, 64);
  EXPECT_EQ(source->properties().height, 48);
  EXPECT_DOUBLE_EQ(source->properties().fps, 25.0);
  EXPECT_EQ(source->properties().frame_count, 12);
  EXPECT_EQ(source->properties().codec, "h264 (avc1)");
  cv::Mat image;
  FrameStamp stamp;
  int k = 0;
  const uchar* buffer = nullptr;
  while (source->Read(&image, &stamp)) {
    ASSERT_EQ(stamp.index, k);
    ASSERT_DOUBLE_EQ(stamp.time_s, k / 25.0);
    const cv::Mat expected = TestFrame(64, 48, k);
    ASSERT_LT(cv::norm(image, expected, cv::NORM_L1) / image.total() / 3, 3.0) << "frame " << k;
    if (k == 1) buffer = image.data;
    if (k > 1) {
      ASSERT_EQ(image.data, buffer) << "buffer reallocated at frame " << k;
    }
    ++k;
  }
  EXPECT_EQ(k, 12);
  EXPECT_EQ(source->status(), StreamStatus::kEnded);
  EXPECT_EQ(source->StatusMessage(), "complete");
  EXPECT_FALSE(source->Read(&image, &stamp));  // stays ended
}

TEST(VideoSink, OddSizeAndGreyFramesAreAccepted) {
  TempDir dir;
  VideoSink sink(dir.File("odd.mp4"), 33, 21, 30.0);
  cv::Mat grey(21, 33, CV_8UC1, cv::Scalar(128));
  for (int k = 0; k < 3; ++k) sink.Write(grey);
  sink.Close();
  const VideoProbe probe = ProbeVideo(dir.File("odd.mp4"));
  EXPECT_EQ(probe.frames_decoded, 3);
  EXPECT_EQ(probe.properties.width, 34);
  EXPECT_EQ(probe.properties.height, 22);
}

TEST(VideoSink, AbandonedSinkLeavesNoFile) {
  TempDir dir;
  {
    VideoSink sink(dir.File("clip.mp4"), 32, 32, 30.0);
    sink.Write(TestFrame(32, 32, 0));
  }
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(VideoSink, MissingFfmpegIsAnError) {
  TempDir dir;
  VideoSinkOptions options;
  options.ffmpeg = "no-such-ffmpeg-binary";
  EXPECT_THROW(VideoSink(dir.File("clip.mp4"), 32, 32, 30.0, options), Error);
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(VideoSinkOptions, CheckNamesTheField) {
  VideoSinkOptions options;
  options.crf = 60;
  try {
    options.Check();
    FAIL();
  } catch (const InvalidOptions& e) {
    EXPECT_STREQ(e.what(), "crf = 60; violated constraint 0 <= crf <= 51");
  }
}

TEST(VideoSource, TruncatedFileEndsWithStatus) {
  TempDir dir;
  const std::string path = WriteClip(dir.File("full.mp4"), 30, 96, 64, true);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  dir.Write("half.mp4", bytes.substr(0, bytes.size() / 2));
  const auto source = OpenVideo(dir.File("half.mp4"));
  EXPECT_EQ(source->properties().frame_count, 30);
  cv::Mat image;
  int frames = 0;
  while (source->Read(&image, nullptr)) ASSERT_LT(++frames, 1000);
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, 30);
  EXPECT_EQ(source->status(), StreamStatus::kTruncated);
  EXPECT_EQ(source->StatusMessage(), "truncated after frame " + std::to_string(frames - 1) +
                                         " (the header promises 30)");
  const VideoProbe probe = ProbeVideo(dir.File("half.mp4"));
  EXPECT_FALSE(probe.readable);
  EXPECT_EQ(probe.frames_decoded, frames);
}

TEST(VideoSource, OpeningErrorsAreOneLine) {
  TempDir dir;
  EXPECT_EQ(OpenError(dir.File("none.mp4")), "cannot open video '" + dir.File("none.mp4") + "': no such file");
  EXPECT_EQ(OpenError(dir.path()), "cannot open video '" + dir.path() + "': is a directory with no images");
  EXPECT_EQ(OpenError(dir.Write("empty.mp4", "")), "cannot open video '" + dir.File("empty.mp4") + "': is empty");
  EXPECT_EQ(OpenError(dir.Write("text.mp4", "not a video at all\n")),
            "cannot open video '" + dir.File("text.mp4") + "': not a video FFmpeg can decode");
}

TEST(VideoSource, ZeroFrameVideoIsAnError) {
  TempDir dir;
  const std::string path = dir.File("zero.avi");
  const std::string command = "ffmpeg -hide_banner -loglevel quiet -f lavfi -i color=s=32x32 "
                              "-frames:v 0 -c:v mjpeg '" + path + "'";
  ASSERT_EQ(std::system(command.c_str()), 0);
  EXPECT_EQ(OpenError(path), "cannot open video '" + path + "': contains no frames");
}

void WriteImages(const TempDir& dir, const std::vector<int>& numbers, const char* pattern) {
  for (const int n : numbers) {
    char name[64];
    std::snprintf(name, sizeof name, pattern, n);
    ASSERT_TRUE(cv::imwrite(dir.File(name), TestFrame(40, 30, n)));
  }
}

TEST(ImageSequence, PatternReadsFramesInOrder) {
  TempDir dir;
  WriteImages(dir, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, "%04d.png");
  dir.Write("notes.txt", "x");
  VideoSourceOptions options;
  options.image_sequence_fps = 50;
  const auto source = OpenVideo(dir.File("%04d.png"), options);
  EXPECT_EQ(source->properties().frame_count, 11);
  EXPECT_TRUE(source->properties().frame_count_exact);
  EXPECT_EQ(source->properties().width, 40);
  cv::Mat image;
  FrameStamp stamp;
  const uchar* buffer = nullptr;
  for (int k = 0; k < 11; ++k) {
    ASSERT_TRUE(source->Read(&image, &stamp));
    EXPECT_DOUBLE_EQ(stamp.time_s, k / 50.0);
    ASSERT_EQ(cv::norm(image, TestFrame(40, 30, k + 1), cv::NORM_INF), 0.0) << k;
    if (k == 1) buffer = image.data;
    if (k > 1) {
      ASSERT_EQ(image.data, buffer) << "buffer reallocated at frame " << k;
    }
  }
  EXPECT_FALSE(source->Read(&image, &stamp));
  EXPECT_EQ(source->status(), StreamStatus::kEnded);
}

TEST(ImageSequence, GapNamesTheMissingFrame) {
  TempDir dir;
  WriteImages(dir, {1, 2, 3, 5, 6}, "%04d.png");
  EXPECT_EQ(OpenError(dir.File("%04d.png")),
            "cannot open image sequence '" + dir.File("%04d.png") + "': missing frame '" +
                dir.File("0004.png") + "' (the files run from '" + dir.File("0001.png") +
                "' to '" + dir.File("0006.png") + "')");
}

TEST(ImageSequence, FolderIsSortedNumerically) {
  TempDir dir;
  WriteImages(dir, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, "frame_%d.png");
  const auto source = OpenVideo(dir.path());
  EXPECT_EQ(source->properties().frame_count, 12);
  cv::Mat image;
  for (int k = 0; k < 12; ++k) {
    ASSERT_TRUE(source->Read(&image, nullptr));
    ASSERT_EQ(cv::norm(image, TestFrame(40, 30, k), cv::NORM_INF), 0.0) << k;
  }
}

TEST(ImageSequence, FolderGapNamesTheMissingFrame) {
  TempDir dir;
  WriteImages(dir, {0, 1, 3}, "f%03d.png");
  EXPECT_EQ(OpenError(dir.path()).find("missing frame '" + dir.File("f002.png") + "'") !=
                std::string::npos,
            true)
      << OpenError(dir.path());
}

TEST(ImageSequence, PatternWithoutMatchesIsAnError) {
  TempDir dir;
  EXPECT_EQ(OpenError(dir.File("%04d.png")),
            "cannot open image sequence '" + dir.File("%04d.png") + "': no files match");
  EXPECT_NE(OpenError(dir.File("%s.png")), "");
}

TEST(ImageSequence, CorruptImageEndsStreamWithFailure) {
  TempDir dir;
  WriteImages(dir, {0, 1}, "%02d.png");
  dir.Write("02.png", "garbage");
  const auto source = OpenVideo(dir.File("%02d.png"));
  cv::Mat image;
  EXPECT_TRUE(source->Read(&image, nullptr));
  EXPECT_TRUE(source->Read(&image, nullptr));
  EXPECT_FALSE(source->Read(&image, nullptr));
  EXPECT_EQ(source->status(), StreamStatus::kFailed);
  EXPECT_NE(source->StatusMessage().find("cannot decode image"), std::string::npos);
}

TEST(VideoSourceOptions, CheckNamesTheField) {
  VideoSourceOptions options;
  options.image_sequence_fps = 0;
  EXPECT_THROW(options.Check(), InvalidOptions);
}

}  // namespace
}  // namespace takeoff::io
