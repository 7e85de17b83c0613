#include "takeoff/io/video_source.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>
#include <utility>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"
#include "takeoff/io/image_sequence.h"

namespace takeoff::io {
namespace {

std::string FourccText(int fourcc) {
  std::string text;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xff);
    if (c >= 32 && c < 127) text += c;
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

// "h264 (avc1)" from the fourcc OpenCV reports.
std::string CodecName(int fourcc) {
  const std::string tag = FourccText(fourcc);
  if (tag.empty()) return "unknown";
  std::string lower;
  for (char c : tag) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const char* name = nullptr;
  if (lower == "avc1" || lower == "avc3" || lower == "h264" || lower == "x264") name = "h264";
  if (lower == "hvc1" || lower == "hev1" || lower == "hevc" || lower == "h265") name = "hevc";
  if (lower == "mp4v" || lower == "fmp4" || lower == "xvid" || lower == "divx" || lower == "mpeg")
    name = "mpeg4";
  if (lower == "mjpg" || lower == "mjpe" || lower == "mjpa") name = "mjpeg";
  if (lower == "vp80" || lower == "vp08" || lower == "vp8") name = "vp8";
  if (lower == "vp90" || lower == "vp09" || lower == "vp9") name = "vp9";
  if (lower == "av01" || lower == "av1") name = "av1";
  if (name == nullptr || lower == name) return tag;
  return std::string(name) + " (" + tag + ")";
}

// True when the file starts with an ISO media 'ftyp' box (MP4, MOV).
bool LooksLikeMp4(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return false;
  char header[8] = {0};
  const bool ok = std::fread(header, 1, sizeof header, file) == sizeof header;
  std::fclose(file);
  return ok && std::memcmp(header + 4, "ftyp", 4) == 0;
}

std::string CannotOpen(const std::string& spec, const std::string& why) {
  return "cannot open video '" + spec + "': " + why;
}

// Decodes a file with FFmpeg through OpenCV.
class VideoFileSource final : public VideoSource {
 public:
  explicit VideoFileSource(const std::string& path) : VideoSource(path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) {
      throw InputError(CannotOpen(path, errno == ENOENT ? "no such file" : std::strerror(errno)));
    }
    if (S_ISDIR(info.st_mode)) throw InputError(CannotOpen(path, "is a directory"));
    if (!S_ISREG(info.st_mode)) throw InputError(CannotOpen(path, "not a regular file"));
    if (info.st_size == 0) throw InputError(CannotOpen(path, "is empty"));
    if (::access(path.c_str(), R_OK) != 0) throw InputError(CannotOpen(path, "permission denied"));
    if (!capture_.open(path, cv::CAP_FFMPEG) || !capture_.isOpened()) {
      throw InputError(CannotOpen(path, LooksLikeMp4(path)
                                            ? "not a video FFmpeg can decode (an MP4 with no "
                                              "frames, or cut short before its index)"
                                            : "not a video FFmpeg can decode"));
    }
    properties_.kind = "video file";
    properties_.width = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
    properties_.height = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
    if (properties_.width <= 0 || properties_.height <= 0) {
      throw InputError(CannotOpen(path, "not a video FFmpeg can decode (no picture size)"));
    }
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    if (!(std::isfinite(fps) && fps > 0 && fps <= 10000)) {
      throw InputError(CannotOpen(path, "has no valid frame rate"));
    }
    properties_.fps = fps;
    const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    properties_.frame_count = std::isfinite(count) && count > 0 ? static_cast<int64_t>(count) : 0;
    properties_.frame_count_exact = false;
    properties_.codec = CodecName(static_cast<int>(capture_.get(cv::CAP_PROP_FOURCC)));
  }

 protected:
  bool ReadImage(cv::Mat* image, std::string* /*failure*/) override {
    return capture_.read(*image);
  }

 private:
  cv::VideoCapture capture_;
};

// A live camera; it never ends on its own.
class CameraSource final : public VideoSource {
 public:
  CameraSource(const std::string& spec, int index, const VideoSourceOptions& options)
      : VideoSource(spec), retries_(options.camera_retries) {
    // Video4Linux, the webcams' and capture cards' interface: CAP_ANY would
    // also probe gphoto2 (still cameras over USB), which is slow and leaks.
    if (!capture_.open(index, cv::CAP_V4L2) || !capture_.isOpened()) {
      throw InputError("cannot open camera " + std::to_string(index) +
                       ": no such device or it is busy");
    }
    properties_.kind = "camera";
    properties_.codec = "camera";
    properties_.width = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_WIDTH));
    properties_.height = static_cast<int>(capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    properties_.fps = std::isfinite(fps) && fps > 0 && fps <= 10000 ? fps : options.camera_fps;
  }

 protected:
  bool ReadImage(cv::Mat* image, std::string* failure) override {
    // A camera may drop a frame now and then; a run of failures means it is gone.
    for (int attempt = 0; attempt < retries_; ++attempt) {
      if (capture_.read(*image) && !image->empty()) return true;
    }
    *failure = "camera stopped delivering frames";
    return false;
  }

 private:
  cv::VideoCapture capture_;
  int retries_;
};

bool ParseCameraIndex(const std::string& spec, int* index) {
  std::string digits = spec;
  const bool prefixed = spec.rfind("camera:", 0) == 0;
  if (prefixed) digits = spec.substr(7);
  if (digits.empty() || digits.size() > 4) return false;
  for (char c : digits) {
    if (c < '0' || c > '9') return false;
  }
  if (!prefixed) {
    struct stat info {};
    if (::stat(spec.c_str(), &info) == 0) return false;  // a file called "0" wins
  }
  *index = std::atoi(digits.c_str());
  return true;
}

}  // namespace

bool VideoSource::Read(cv::Mat* image, FrameStamp* stamp) {
  TAKEOFF_CHECK(image != nullptr);
  if (status_ != StreamStatus::kReading) return false;
  std::string failure;
  bool ok = false;
  if (primed_) {
    std::swap(*image, primed_image_);
    primed_image_.release();
    primed_ = false;
    ok = true;
  } else {
    ok = ReadImage(image, &failure);
  }
  if (ok && (image->empty() || image->type() != CV_8UC3 || image->cols != properties_.width ||
             image->rows != properties_.height)) {
    failure = "frame " + std::to_string(frames_read_) + " is " + std::to_string(image->cols) +
              "x" + std::to_string(image->rows) + ", not " + std::to_string(properties_.width) +
              "x" + std::to_string(properties_.height) + " 8-bit colour";
    ok = false;
  }
  if (!ok) {
    if (!failure.empty()) {
      status_ = StreamStatus::kFailed;
      failure_ = failure;
    } else if (properties_.frame_count > 0 && frames_read_ < properties_.frame_count) {
      status_ = StreamStatus::kTruncated;
    } else {
      status_ = StreamStatus::kEnded;
    }
    return false;
  }
  if (stamp != nullptr) {
    stamp->index = frames_read_;
    stamp->time_s = static_cast<double>(frames_read_) / properties_.fps;
  }
  ++frames_read_;
  return true;
}

bool VideoSource::Prime() {
  TAKEOFF_CHECK(frames_read_ == 0 && !primed_);
  std::string failure;
  if (!ReadImage(&primed_image_, &failure) || primed_image_.empty()) {
    failure_ = failure;
    return false;
  }
  if (properties_.width == 0 && properties_.height == 0) {
    properties_.width = primed_image_.cols;
    properties_.height = primed_image_.rows;
  }
  primed_ = true;
  return true;
}

std::string VideoSource::StatusMessage() const {
  const std::string after = "after frame " + std::to_string(frames_read_ - 1);
  switch (status_) {
    case StreamStatus::kReading:
      return "reading";
    case StreamStatus::kEnded:
      return "complete";
    case StreamStatus::kTruncated:
      return frames_read_ == 0 ? "truncated before the first frame"
                               : "truncated " + after + " (the header promises " +
                                     std::to_string(properties_.frame_count) + ")";
    case StreamStatus::kFailed:
      return "failed " + after + ": " + failure_;
  }
  return "unknown";
}

void VideoSourceOptions::Check() const {
  CheckOption(std::isfinite(image_sequence_fps) && image_sequence_fps > 0 &&
                  image_sequence_fps <= 10000,
              "image_sequence_fps", image_sequence_fps, "0 < image_sequence_fps <= 10000");
  CheckOption(std::isfinite(camera_fps) && camera_fps > 0 && camera_fps <= 10000, "camera_fps",
              camera_fps, "0 < camera_fps <= 10000");
  CheckOption(camera_retries >= 1, "camera_retries", camera_retries, "camera_retries >= 1");
}

void QuietVideoBackends() {
  static std::once_flag once;
  std::call_once(once, [] {
    // OpenCV's FFmpeg wrapper reads this once, when it first loads FFmpeg;
    // AV_LOG_QUIET (-8) drops FFmpeg's "[mov,mp4...] moov atom not found".
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
    cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
  });
}

std::unique_ptr<VideoSource> OpenVideo(const std::string& spec,
                                       const VideoSourceOptions& options) {
  options.Check();
  QuietVideoBackends();
  if (spec.empty()) throw InputError("cannot open video '': empty path");
  std::unique_ptr<VideoSource> source;
  int camera = 0;
  struct stat info {};
  const bool is_directory = ::stat(spec.c_str(), &info) == 0 && S_ISDIR(info.st_mode);
  if (spec.find('%') != std::string::npos) {
    source = internal::OpenImageSequence(spec, options.image_sequence_fps);
  } else if (is_directory) {
    source = internal::OpenImageFolder(spec, options.image_sequence_fps);
  } else if (ParseCameraIndex(spec, &camera)) {
    source = std::make_unique<CameraSource>(spec, camera, options);
  } else {
    source = std::make_unique<VideoFileSource>(spec);
  }
  if (!source->Prime()) {
    const VideoProperties& p = source->properties();
    if (p.kind == "video file") {
      throw InputError(CannotOpen(spec, p.frame_count == 0
                                            ? "contains no frames"
                                            : "no frame could be decoded (header says " +
                                                  std::to_string(p.frame_count) + " frames)"));
    }
    throw InputError(CannotOpen(spec, source->failure_.empty() ? "delivered no frame"
                                                               : source->failure_));
  }
  return source;
}

}  // namespace takeoff::io
