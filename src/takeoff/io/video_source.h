#pragma once

// Sources of frames: video files (anything FFmpeg decodes), image sequences
// and live cameras, behind one interface.
//
// Frame k is at time k / fps (formats.md). Frames are 8-bit BGR (CV_8UC3),
// delivered into a caller-owned cv::Mat whose buffer is reused, so a reading
// loop allocates nothing after its first frame. A stream that ends early
// (truncated or corrupt file, unplugged camera) is not an exception: Read()
// returns false and status() says why ("truncated after frame 41").
//
// To add a kind of source:
//   1. derive from VideoSource in a .cc file and implement ReadImage();
//      fill properties_ in the constructor and throw InputError
//      ("cannot open video '<spec>': <why>") when it cannot open;
//   2. recognise its spec in OpenVideo() (video_source.cc);
//   3. add a test to tests/io/video_source_test.cc.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

namespace takeoff::io {

struct VideoSourceOptions;

// What a source knows about its stream before reading it.
struct VideoProperties {
  double fps = 0.0;                // frames per second (> 0)
  int width = 0;                   // pixels
  int height = 0;                  // pixels
  int64_t frame_count = 0;         // from the header; 0 when unknown (camera)
  bool frame_count_exact = false;  // true for image sequences, false for headers' estimates
  std::string codec;               // "h264 (avc1)", "png images", "camera"
  std::string kind;                // "video file", "image sequence" or "camera"
};

// Where a stream stands.
enum class StreamStatus {
  kReading,    // more frames may come
  kEnded,      // all frames delivered
  kTruncated,  // ended before the header's frame count (truncated or corrupt data)
  kFailed,     // the device or file stopped delivering (camera unplugged, frame of wrong size)
};

// Index and time of a delivered frame.
struct FrameStamp {
  int64_t index = 0;   // counts from 0
  double time_s = 0.0; // index / fps
};

// A stream of frames. Not thread-safe; not copyable.
class VideoSource {
 public:
  virtual ~VideoSource() = default;
  VideoSource(const VideoSource&) = delete;
  VideoSource& operator=(const VideoSource&) = delete;

  // Reads the next frame into `image` (CV_8UC3, reusing its buffer) and its
  // stamp into `stamp` (may be null). Returns false at the end of the stream
  // or on failure, and from then on without touching the backend again.
  bool Read(cv::Mat* image, FrameStamp* stamp);

  // Stream properties (fixed at opening).
  const VideoProperties& properties() const { return properties_; }
  // What the spec named ("clip.mp4", "frames/%04d.png", "camera:0").
  const std::string& spec() const { return spec_; }
  // Frames delivered so far.
  int64_t frames_read() const { return frames_read_; }
  // Where the stream stands.
  StreamStatus status() const { return status_; }
  // Human-readable status: "reading", "complete", "truncated after frame 41
  // (the header promises 90)", "failed after frame 12: ...".
  std::string StatusMessage() const;

 protected:
  explicit VideoSource(std::string spec) : spec_(std::move(spec)) {}
  // Decodes the next frame into `image`; returns false when there is none.
  // May set *failure to a reason when the stop is an error, not the end.
  virtual bool ReadImage(cv::Mat* image, std::string* failure) = 0;

  VideoProperties properties_;

 private:
  friend std::unique_ptr<VideoSource> OpenVideo(const std::string& spec,
                                                const VideoSourceOptions& options);
  // Decodes the first frame ahead (to fail at opening, not at the first Read).
  bool Prime();

  std::string spec_;
  int64_t frames_read_ = 0;
  StreamStatus status_ = StreamStatus::kReading;
  std::string failure_;
  cv::Mat primed_image_;
  bool primed_ = false;
};

// How OpenVideo interprets and opens a spec.
struct VideoSourceOptions {
  double image_sequence_fps = 30.0;   // image sequences carry no frame rate
  double camera_fps = 30.0;           // used when the camera reports none
  int camera_retries = 30;            // consecutive failed grabs before a camera counts as lost
  void Check() const;                 // throws InvalidOptions naming the field
};

// Opens `spec`:
//   - a path containing '%' (printf pattern such as "frames/%04d.png"): image sequence;
//   - a directory: the images in it, sorted by name (numerically when all names
//     share one numbered pattern);
//   - "camera:N", or a bare number N that is not an existing file: camera N;
//   - anything else: a video file decoded by FFmpeg.
// Throws takeoff::InputError with one line, e.g.
//   cannot open video 'x.mp4': no such file | is a directory | is empty |
//   not a video FFmpeg can decode | contains no frames
//   image sequence 'f/%04d.png' is missing frame 'f/0007.png' (found 0001 to 0030)
// The first frame is decoded while opening, so a source that opens delivers
// at least one frame.
std::unique_ptr<VideoSource> OpenVideo(const std::string& spec,
                                       const VideoSourceOptions& options = {});

// Silences FFmpeg's and OpenCV's own logging on stderr, so that errors reach
// the user as one line. Called by OpenVideo; idempotent.
void QuietVideoBackends();

}  // namespace takeoff::io
