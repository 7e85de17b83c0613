#include "takeoff/pipeline/detection_ahead.h"

namespace takeoff::pipeline {

DetectionAhead::DetectionAhead(track::KeypointSource* source) : source_(source), thread_([this] { Run(); }) {}

DetectionAhead::~DetectionAhead() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void DetectionAhead::Start(int64_t index, const cv::Mat* image, const cv::Rect& hint,
                           track::KeypointEvidence* out) {
  Wait();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    index_ = index;
    image_ = image;
    hint_ = hint;
    out_ = out;
    result_ = false;
    error_ = nullptr;
    requested_ = true;
    running_ = true;
  }
  changed_.notify_all();
}

bool DetectionAhead::Wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [this] { return !running_; });
  if (error_) {
    std::exception_ptr error = error_;
    error_ = nullptr;
    std::rethrow_exception(error);
  }
  const bool result = result_;
  result_ = false;
  return result;
}

void DetectionAhead::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [this] { return stop_ || requested_; });
    if (stop_) return;
    requested_ = false;
    lock.unlock();
    bool result = false;
    std::exception_ptr error;
    try {
      result = source_->Detect(index_, *image_, hint_, out_);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    result_ = result;
    error_ = error;
    running_ = false;
    changed_.notify_all();
  }
}

}  // namespace takeoff::pipeline
