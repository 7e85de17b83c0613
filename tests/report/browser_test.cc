// report.html in a real browser: headless Chromium (Debian's `chromium`,
// installed by scripts/setup.sh) loads the page, which must log nothing to
// the console, show every jump card and load every picture; a screenshot of
// it must come out. Skipped, saying why, only when chromium is not installed.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "takeoff/report/coach_outputs.h"
#include "tests/report/synthetic_analysis.h"
#include "tests/testing/takeoff_program.h"

namespace takeoff::report {
namespace {

using testing::Quote;
using testing::Slurp;
using testing::TempDir;

std::string FindChromium() {
  for (const char* name : {"chromium", "chromium-browser"}) {
    const std::string command = std::string("command -v ") + name + " >/dev/null 2>&1";
    if (std::system(command.c_str()) == 0) return name;
  }
  return "";
}

// Runs chromium headless on `url` with `what` (--dump-dom, --screenshot=...).
int RunChromium(const std::string& chromium, const TempDir& dir, const std::string& what,
                const std::string& url, const std::string& out, const std::string& err) {
  const std::string command =
      "timeout 120 " + chromium +
      " --headless --no-sandbox --disable-gpu --no-first-run --allow-file-access-from-files"
      " --user-data-dir=" +
      Quote(dir.File("profile")) +
      " --enable-logging=stderr --v=0 --virtual-time-budget=5000 --window-size=1200,3000 " + what +
      " " + Quote(url) + " >" + Quote(out) + " 2>" + Quote(err) + " </dev/null";
  return std::system(command.c_str());
}

// A page that loads report.html in a frame and writes what it sees of it.
constexpr const char* kHarness = R"html(<!DOCTYPE html>
<html><head><meta charset="utf-8"><link rel="icon" href="data:,"></head><body>
<iframe id="report" src="report.html" style="width:1200px;height:3000px"></iframe>
<script>
document.getElementById('report').addEventListener('load', () => {
  const doc = document.getElementById('report').contentDocument;
  const cards = [...doc.querySelectorAll('section.jump-card')];
  const shown = cards.filter(c => {
    const r = c.getBoundingClientRect();
    return r.width > 0 && r.height > 0 && getComputedStyle(c).visibility !== 'hidden';
  });
  const images = [...doc.querySelectorAll('img')];
  const loaded = images.filter(i => i.complete && i.naturalWidth > 0);
  const plots = [...doc.querySelectorAll('svg.plot')].filter(s => s.getBoundingClientRect().height > 0);
  const out = document.createElement('pre');
  out.id = 'result';
  out.textContent = 'cards=' + cards.length + ' shown=' + shown.length + ' images=' + images.length +
      ' loaded=' + loaded.length + ' plots=' + plots.length;
  document.body.appendChild(out);
});
</script></body></html>
)html";

TEST(ReportInBrowser, ShowsEveryJumpCardWithoutConsoleErrors) {
  const std::string chromium = FindChromium();
  if (chromium.empty()) {
    GTEST_SKIP() << "chromium is not installed (scripts/setup.sh installs Debian's chromium); "
                    "the browser test of report.html did not run";
  }
  TempDir dir;
  testing::SyntheticAnalysisSpec spec;
  spec.num_frames = 90;
  io::AnalysisFile a = testing::SyntheticAnalysis(spec);
  // A second jump later in the clip.
  io::JumpRecord second = a.jumps[0];
  second.skill = io::Skill::kStraightJump;
  second.start_frame = 60;
  second.takeoff_frame = 65;
  second.landing_frame = 75;
  second.end_frame = 85;
  a.jumps.push_back(second);
  testing::WriteTestVideo(dir.File("clip.mp4"), 90, 320, 240, 30.0);
  CoachOutputOptions options;
  options.athlete_name = "Browser Test";
  WriteCoachOutputs(a, dir.File("clip.mp4"), dir.path(), options);
  dir.Write("harness.html", kHarness);

  ASSERT_EQ(RunChromium(chromium, dir, "--dump-dom", "file://" + dir.File("harness.html"),
                        dir.File("dom.html"), dir.File("dom.err")),
            0)
      << Slurp(dir.File("dom.err"));
  const std::string dom = Slurp(dir.File("dom.html"));
  const std::string err = Slurp(dir.File("dom.err"));
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      dom, m, std::regex(R"(cards=(\d+) shown=(\d+) images=(\d+) loaded=(\d+) plots=(\d+))")))
      << "the harness did not report; chromium said:\n"
      << err;
  EXPECT_EQ(m[1], "2");
  EXPECT_EQ(m[2], "2") << "a jump card is not shown";
  EXPECT_EQ(m[3], "6");  // take-off, apex and landing of both jumps
  EXPECT_EQ(m[4], "6") << "a key frame picture did not load";
  EXPECT_GE(std::stoi(m[5]), 7);
  // Chromium logs every console message (errors, warnings, uncaught exceptions) as CONSOLE.
  std::smatch console;
  EXPECT_FALSE(std::regex_search(err, console, std::regex("CONSOLE[^\n]*")))
      << "console message: " << console.str();

  ASSERT_EQ(
      RunChromium(chromium, dir, "--screenshot=" + dir.File("report.png"),
                  "file://" + dir.File("report.html"), dir.File("shot.out"), dir.File("shot.err")),
      0)
      << Slurp(dir.File("shot.err"));
  const cv::Mat shot = cv::imread(dir.File("report.png"));
  ASSERT_FALSE(shot.empty()) << "no screenshot";
  EXPECT_EQ(shot.cols, 1200);
  cv::Scalar mean, stddev;
  cv::meanStdDev(shot, mean, stddev);
  EXPECT_GT(stddev[0], 10.0) << "the screenshot is blank";
}

}  // namespace
}  // namespace takeoff::report
