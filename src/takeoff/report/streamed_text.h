#pragma once

// Internal to report: text written straight to the temporary file of an
// io::AtomicFile in blocks of 1 MiB, for the outputs as long as the video
// (frames.csv, keypoints.trc, skeleton.bvh), so a long video's file is never
// held whole in memory. The destination appears only on Commit(), complete;
// destroyed without it, nothing is left behind (atomic_file.h).

#include <string>
#include <string_view>

#include "takeoff/io/atomic_file.h"

namespace takeoff::report::internal {

class StreamedText {
 public:
  // Creates the temporary file next to `path` (throws as AtomicFile does).
  explicit StreamedText(const std::string& path) : file_(path) { buffer_.reserve(kBlockBytes); }
  StreamedText(const StreamedText&) = delete;
  StreamedText& operator=(const StreamedText&) = delete;

  // Appends `text`; writes the block out first when `text` would overflow it
  // (so the buffer never regrows), and a text longer than a block directly.
  void operator()(std::string_view text) {
    if (buffer_.size() + text.size() > kBlockBytes) Flush();
    if (text.size() >= kBlockBytes) {
      file_.Write(text);
    } else {
      buffer_ += text;
    }
  }
  // Writes the rest and renames the file into place.
  void Commit() {
    Flush();
    file_.Commit();
  }

 private:
  static constexpr size_t kBlockBytes = size_t{1} << 20;
  void Flush() {
    file_.Write(buffer_);
    buffer_.clear();
  }
  io::AtomicFile file_;
  std::string buffer_;
};

}  // namespace takeoff::report::internal
