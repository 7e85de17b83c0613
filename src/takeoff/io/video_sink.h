#pragma once

// Writes H.264 MP4 by piping raw BGR frames into the `ffmpeg` program
// (libx264, yuv420p), since OpenCV's VideoWriter on Debian may lack H.264.
// The file appears under its name only when Close() succeeds (see
// atomic_file.h): a crash or an error never leaves a half-written video.
// The moov atom is written first (+faststart), so a cut file still opens.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "takeoff/io/atomic_file.h"

namespace takeoff::io {

// How VideoSink encodes.
struct VideoSinkOptions {
  int crf = 18;                      // x264 constant rate factor, 0 (lossless) .. 51
  std::string preset = "veryfast";   // x264 preset (ultrafast .. veryslow)
  std::string ffmpeg = "ffmpeg";     // program to run, looked up on PATH
  void Check() const;                // throws InvalidOptions naming the field
};


// An H.264 MP4 being written. Not thread-safe; not copyable.
class VideoSink {
 public:
  // How to encode (see VideoSinkOptions).
  using Options = VideoSinkOptions;

  // Starts ffmpeg for `width` x `height` frames at `fps`. Odd sizes are padded
  // to even ones (yuv420p needs them) with one black row or column.
  // Throws InvalidOptions for bad sizes or options, takeoff::Error when
  // ffmpeg cannot be started or the directory is not writable.
  VideoSink(const std::string& path, int width, int height, double fps,
            const Options& options = {});
  // Abandons the file unless Close() succeeded.
  ~VideoSink();
  VideoSink(const VideoSink&) = delete;
  VideoSink& operator=(const VideoSink&) = delete;

  // Appends one frame: CV_8UC3 (BGR) or CV_8UC1, of the size given at construction.
  void Write(const cv::Mat& image);
  // Finishes the file and moves it to `path`; throws takeoff::Error naming the
  // file and ffmpeg's complaint on failure (then no file is left).
  void Close();

  // Frames written so far.
  int64_t frames_written() const { return frames_written_; }
  // Destination path.
  const std::string& path() const { return file_.path(); }

 private:
  void Send(const unsigned char* data, size_t size);
  // Waits for ffmpeg; returns its first error line, or "" when it exited 0.
  std::string Finish();

  AtomicFile file_;
  std::string log_path_;
  int width_;
  int height_;
  int socket_ = -1;
  int pid_ = -1;
  bool closed_ = false;
  int64_t frames_written_ = 0;
  cv::Mat colour_;  // grey frames converted here, allocated once
};

}  // namespace takeoff::io
