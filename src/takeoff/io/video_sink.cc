#include "takeoff/io/video_sink.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "takeoff/core/check.h"
#include "takeoff/core/error.h"

extern char** environ;

namespace takeoff::io {
namespace {

std::string FormatDouble(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.10g", value);
  return text;
}

std::string FirstLineOfFile(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "r");
  if (file == nullptr) return "";
  char line[512] = {0};
  std::string text;
  if (std::fgets(line, sizeof line, file) != nullptr) text = line;
  std::fclose(file);
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

}  // namespace

void VideoSinkOptions::Check() const {
  CheckOption(crf >= 0 && crf <= 51, "crf", crf, "0 <= crf <= 51");
  const char* presets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast",
                           "medium",    "slow",      "slower",   "veryslow"};
  bool known = false;
  for (const char* p : presets) known = known || preset == p;
  if (!known) {
    throw InvalidOptions("preset = " + preset +
                         "; violated constraint preset is an x264 preset (ultrafast .. veryslow)");
  }
  if (ffmpeg.empty()) throw InvalidOptions("ffmpeg = ''; violated constraint ffmpeg is not empty");
}

VideoSink::VideoSink(const std::string& path, int width, int height, double fps,
                     const Options& options)
    : file_(path), log_path_(file_.temp_path() + ".log"), width_(width), height_(height) {
  options.Check();
  CheckOption(width > 0 && width <= 20000, "width", width, "0 < width <= 20000");
  CheckOption(height > 0 && height <= 20000, "height", height, "0 < height <= 20000");
  CheckOption(std::isfinite(fps) && fps > 0 && fps <= 10000, "fps", fps, "0 < fps <= 10000");

  std::vector<std::string> args = {options.ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "bgr24", "-video_size",
                                   std::to_string(width) + "x" + std::to_string(height),
                                   "-framerate", FormatDouble(fps), "-i", "pipe:0", "-an"};
  if (width % 2 != 0 || height % 2 != 0) {
    args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"});
  }
  args.insert(args.end(), {"-c:v", "libx264", "-preset", options.preset, "-crf",
                           std::to_string(options.crf), "-pix_fmt", "yuv420p", "-movflags",
                           "+faststart", "-f", "mp4", file_.temp_path()});

  // A socket, not a pipe: send(MSG_NOSIGNAL) reports a dead ffmpeg as EPIPE
  // instead of killing this process with SIGPIPE.
  int sockets[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sockets) != 0) {
    throw Error(ExitCode::kFailure, "cannot write video '" + path + "': socketpair: " +
                                        std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, sockets[1], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_path_.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0600);
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int spawn_error =
      ::posix_spawnp(&pid, options.ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(sockets[1]);
  if (spawn_error != 0) {
    ::close(sockets[0]);
    ::unlink(log_path_.c_str());
    throw Error(ExitCode::kFailure,
                "cannot write video '" + path + "': cannot run '" + options.ffmpeg + "': " +
                    (spawn_error == ENOENT ? std::string("not found on PATH")
                                           : std::strerror(spawn_error)));
  }
  socket_ = sockets[0];
  pid_ = pid;
}

VideoSink::~VideoSink() {
  if (closed_) return;
  if (pid_ > 0) ::kill(pid_, SIGKILL);
  Finish();
  file_.Abandon();
}

void VideoSink::Send(const unsigned char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::send(socket_, data, size, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      const std::string complaint = Finish();
      closed_ = true;
      file_.Abandon();
      throw Error(ExitCode::kFailure,
                  "cannot write video '" + path() + "': ffmpeg stopped: " +
                      (complaint.empty() ? std::strerror(error) : complaint));
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
}

void VideoSink::Write(const cv::Mat& image) {
  TAKEOFF_CHECK(!closed_);
  TAKEOFF_CHECK(image.cols == width_ && image.rows == height_);
  TAKEOFF_CHECK(image.type() == CV_8UC3 || image.type() == CV_8UC1);
  const cv::Mat* frame = &image;
  if (image.type() == CV_8UC1) {
    cv::cvtColor(image, colour_, cv::COLOR_GRAY2BGR);
    frame = &colour_;
  }
  const size_t row_bytes = static_cast<size_t>(width_) * 3;
  if (frame->isContinuous()) {
    Send(frame->data, row_bytes * static_cast<size_t>(height_));
  } else {
    for (int y = 0; y < height_; ++y) Send(frame->ptr<unsigned char>(y), row_bytes);
  }
  ++frames_written_;
}

std::string VideoSink::Finish() {
  if (socket_ >= 0) ::close(socket_);
  socket_ = -1;
  std::string complaint;
  if (pid_ > 0) {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      complaint = FirstLineOfFile(log_path_);
      if (complaint.empty()) {
        complaint = WIFEXITED(status) ? "ffmpeg exited with status " +
                                            std::to_string(WEXITSTATUS(status))
                                      : "ffmpeg was killed by signal " +
                                            std::to_string(WTERMSIG(status));
      }
    }
  }
  ::unlink(log_path_.c_str());
  return complaint;
}

void VideoSink::Close() {
  TAKEOFF_CHECK(!closed_);
  const std::string complaint = Finish();
  closed_ = true;
  if (!complaint.empty()) {
    file_.Abandon();
    throw Error(ExitCode::kFailure, "cannot write video '" + path() + "': " + complaint);
  }
  file_.Commit();
}

}  // namespace takeoff::io
