#pragma once

// Atomic file replacement, used by every writer of the library: the data goes
// to a temporary file in the destination's directory, is flushed to disk
// (fsync), and is renamed over the destination only when complete. Readers
// therefore see the old file or the whole new one, and a crash or a failed
// write never leaves a half-written file under the destination's name.

#include <string>
#include <string_view>

namespace takeoff::io {

// A temporary file that becomes `path` on Commit(). The destructor removes the
// temporary file unless Commit() succeeded. Not copyable.
class AtomicFile {
 public:
  // Creates the temporary file next to `path`; throws takeoff::Error
  // (ExitCode::kFailure) when the directory is not writable.
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  // Appends bytes; throws takeoff::Error on a failed write (full disk, ...).
  void Write(std::string_view bytes);
  // Flushes to disk and renames the temporary file to `path`; throws
  // takeoff::Error on failure (then nothing is left behind).
  void Commit();
  // Removes the temporary file now; `path` is left untouched.
  void Abandon();

  // Destination path.
  const std::string& path() const { return path_; }
  // Where the bytes go until Commit(); another process may write here too
  // (VideoSink lets ffmpeg write it).
  const std::string& temp_path() const { return temp_path_; }

 private:
  std::string path_;
  std::string temp_path_;
  int fd_ = -1;
  bool done_ = false;
};

// Replaces `path` with `contents` atomically (see AtomicFile).
void WriteFileAtomically(const std::string& path, std::string_view contents);

// Reads a whole file; throws takeoff::InputError
// "cannot read <what> '<path>': no such file | is a directory | ..." .
std::string ReadWholeFile(const std::string& path, const std::string& what);

}  // namespace takeoff::io
