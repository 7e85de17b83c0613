#include "takeoff/io/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <utility>
#include <vector>

#include "takeoff/core/error.h"

namespace takeoff::io {
namespace {

[[noreturn]] void WriteFailed(const std::string& path, const std::string& what, int error) {
  throw Error(ExitCode::kFailure,
              "cannot write '" + path + "': " + what + ": " + std::strerror(error));
}

void SyncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: some file systems refuse directory fds
  ::fsync(fd);
  ::close(fd);
}

std::string ParentDirectory(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

AtomicFile::AtomicFile(std::string path) : path_(std::move(path)) {
  const std::filesystem::path target(path_);
  std::string name = target.filename().string();
  if (name.empty()) WriteFailed(path_, "not a file name", EINVAL);
  // Keep the extension at the end so tools that look at it (ffmpeg) still can.
  const std::string extension = target.extension().string();
  std::string templ = ParentDirectory(path_) + "/." + name + ".tmp-XXXXXX" + extension;
  std::vector<char> buffer(templ.begin(), templ.end());
  buffer.push_back('\0');
  fd_ = ::mkstemps(buffer.data(), static_cast<int>(extension.size()));
  if (fd_ < 0) WriteFailed(path_, "cannot create a temporary file", errno);
  ::fcntl(fd_, F_SETFD, FD_CLOEXEC);
  temp_path_ = buffer.data();
}

AtomicFile::~AtomicFile() {
  if (!done_) Abandon();
}

void AtomicFile::Write(std::string_view bytes) {
  if (done_) WriteFailed(path_, "file already closed", EBADF);
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      Abandon();
      WriteFailed(path_, "write failed", error);
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
}

void AtomicFile::Commit() {
  if (done_) WriteFailed(path_, "file already closed", EBADF);
  if (::fsync(fd_) != 0) {
    const int error = errno;
    Abandon();
    WriteFailed(path_, "fsync failed", error);
  }
  if (::close(fd_) != 0) {
    fd_ = -1;
    const int error = errno;
    Abandon();
    WriteFailed(path_, "close failed", error);
  }
  fd_ = -1;
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    Abandon();
    WriteFailed(path_, "rename failed", error);
  }
  done_ = true;
  SyncDirectory(ParentDirectory(path_));
}

void AtomicFile::Abandon() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!done_) ::unlink(temp_path_.c_str());
  done_ = true;
}

void WriteFileAtomically(const std::string& path, std::string_view contents) {
  AtomicFile file(path);
  file.Write(contents);
  file.Commit();
}

std::string ReadWholeFile(const std::string& path, const std::string& what) {
  const std::string prefix = "cannot read " + what + " '" + path + "': ";
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw InputError(prefix + (errno == ENOENT ? std::string("no such file") : std::strerror(errno)));
  }
  if (S_ISDIR(info.st_mode)) throw InputError(prefix + "is a directory");
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw InputError(prefix + std::strerror(errno));
  std::string contents;
  char buffer[1 << 16];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) contents.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw InputError(prefix + "read error");
  return contents;
}

}  // namespace takeoff::io
