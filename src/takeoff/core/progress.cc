#include "takeoff/core/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace takeoff {

bool StderrIsTerminal() { return isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, int64_t total, bool enabled)
    : label_(std::move(label)),
      total_(std::max<int64_t>(total, 0)),
      active_(enabled && StderrIsTerminal()),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (!finished_) Finish();
}

void ProgressBar::Update(int64_t done) {
  done_ = done;
  if (!active_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  Draw(false);
}

void ProgressBar::Finish() {
  if (finished_) return;
  finished_ = true;
  if (!active_) return;
  Draw(true);
  std::fputc('\n', stderr);
}

void ProgressBar::Draw(bool final) {
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed_s > 0 ? static_cast<double>(done_) / elapsed_s : 0.0;
  constexpr int kWidth = 30;
  char bar[kWidth + 1];
  const double fraction =
      total_ > 0 ? std::clamp(static_cast<double>(done_) / static_cast<double>(total_), 0.0, 1.0)
                 : 0.0;
  const int filled = static_cast<int>(fraction * kWidth);
  for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
  bar[kWidth] = '\0';
  if (total_ > 0) {
    const double left_s = rate > 0 ? static_cast<double>(total_ - done_) / rate : 0.0;
    std::fprintf(stderr, "\r%s [%s] %lld/%lld frames  %.1f fps  %s%.0f s", label_.c_str(), bar,
                 static_cast<long long>(done_), static_cast<long long>(total_), rate,
                 final ? "took " : "left ", final ? elapsed_s : left_s);
  } else {
    std::fprintf(stderr, "\r%s %lld frames  %.1f fps  %.0f s", label_.c_str(),
                 static_cast<long long>(done_), rate, elapsed_s);
  }
  std::fflush(stderr);
}

}  // namespace takeoff
