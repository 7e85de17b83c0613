#pragma once

// A progress bar on stderr for long work: frames done, frames per second and
// time left. It draws only when enabled and stderr is a terminal, so logs and
// pipes never receive control characters.

#include <chrono>
#include <cstdint>
#include <string>

namespace takeoff {

class ProgressBar {
 public:
  // `total` may be 0 when unknown (then no time left is shown).
  // `enabled` is false under --quiet; the bar also stays silent when stderr
  // is not a terminal.
  ProgressBar(std::string label, int64_t total, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // Records that `done` items are finished; redraws at most 10 times a second.
  void Update(int64_t done);
  // Draws the final state and ends the line. Called by the destructor if needed.
  void Finish();

  // Whether this bar draws at all.
  bool active() const { return active_; }

 private:
  void Draw(bool final);

  std::string label_;
  int64_t total_;
  int64_t done_ = 0;
  bool active_;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

// True when file descriptor 2 is a terminal.
bool StderrIsTerminal();

}  // namespace takeoff
