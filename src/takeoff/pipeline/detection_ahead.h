#pragma once

// Runs a KeypointSource one frame ahead on its own thread: while the tracker
// works on frame t, the detector works on frame t + 1, so a learned cue adds
// little to the frame time when a core is free. One request at a time; the
// thread lives as long as the object. Nothing is allocated per frame.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>

#include "takeoff/track/keypoint_evidence.h"

namespace takeoff::pipeline {

class DetectionAhead {
 public:
  explicit DetectionAhead(track::KeypointSource* source);
  ~DetectionAhead();
  DetectionAhead(const DetectionAhead&) = delete;
  DetectionAhead& operator=(const DetectionAhead&) = delete;

  // Starts source->Detect(index, *image, hint, out); `image` and `out` must
  // stay untouched until Wait() returns. At most one request is running.
  void Start(int64_t index, const cv::Mat* image, const cv::Rect& hint, track::KeypointEvidence* out);
  // Waits for the running request; returns what Detect returned (false when
  // none was started). Rethrows what Detect threw.
  bool Wait();

 private:
  void Run();

  track::KeypointSource* source_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool requested_ = false;
  bool running_ = false;
  bool stop_ = false;
  bool result_ = false;
  std::exception_ptr error_;
  int64_t index_ = 0;
  const cv::Mat* image_ = nullptr;
  cv::Rect hint_;
  track::KeypointEvidence* out_ = nullptr;
  std::thread thread_;
};

}  // namespace takeoff::pipeline
