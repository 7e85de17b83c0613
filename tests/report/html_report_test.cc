// report.html: self-contained, one card per jump with every formats.md
// metric and its confidence, pictures, plots, warnings where tracking failed.

#include "takeoff/report/html_report.h"

#include <gtest/gtest.h>

#include "takeoff/report/svg_plot.h"
#include "tests/report/synthetic_analysis.h"

namespace takeoff::report {
namespace {

using testing::SyntheticAnalysis;
using testing::SyntheticAnalysisSpec;

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

ReportPage Page() { return {"Ann Example", 1'766'016'000, "clip.mp4", {}}; }

TEST(ReportHtml, OneCardPerJumpWithEveryFormatsMetric) {
  io::AnalysisFile a = SyntheticAnalysis();
  a.jumps.push_back(a.jumps[0]);
  a.jumps.back().skill = io::Skill::kSplitLeap;
  const std::string html = ReportHtml(a, Page());
  EXPECT_EQ(Count(html, "<section class=\"jump-card\""), 2);
  EXPECT_NE(html.find("id=\"jump-2\""), std::string::npos);
  for (const char* field : {"skill",
                            "skill_confidence",
                            "start_frame",
                            "takeoff_frame",
                            "landing_frame",
                            "end_frame",
                            "takeoff_time_s",
                            "landing_time_s",
                            "flight_time_s",
                            "takeoff_velocity_mps",
                            "takeoff_speed_mps",
                            "takeoff_angle_deg",
                            "height_m",
                            "height_from_flight_time_m",
                            "com_peak_height_m",
                            "distance_m",
                            "somersault_deg",
                            "twist_deg",
                            "max_split_deg",
                            "base_of_support_at_takeoff_m"}) {
    EXPECT_EQ(Count(html, std::string("<code>") + field + "</code>"), 2) << field;
  }
  EXPECT_NE(html.find("Ann Example"), std::string::npos);
  EXPECT_NE(html.find("split leap"), std::string::npos);
  EXPECT_NE(html.find("Jump more steeply."), std::string::npos);
}

TEST(ReportHtml, IsSelfContained) {
  const std::string html = ReportHtml(SyntheticAnalysis(), Page());
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("href=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<link rel=\"stylesheet\""), std::string::npos);
  EXPECT_GE(Count(html, "<svg class=\"plot\""), 5);  // COM, velocity, angles, what-if, jump window
  EXPECT_NE(html.find("optimum 80.0"), std::string::npos);
}

TEST(ReportHtml, EmbedsTheKeyFramesAsImages) {
  ReportPage page = Page();
  page.key_frames.resize(1);
  page.key_frames[0].takeoff = {20, {0xff, 0xd8, 0xff, 0xe0}};
  page.key_frames[0].apex = {30, {0xff, 0xd8, 0xff, 0xe1}};
  page.key_frames[0].landing = {40, {}};
  const std::string html = ReportHtml(SyntheticAnalysis(), page);
  EXPECT_EQ(Count(html, "src=\"data:image/jpeg;base64,"), 2);
  EXPECT_NE(html.find("/9j/4A=="), std::string::npos);  // the take-off bytes
  EXPECT_NE(html.find("frame 40 is not in the video"), std::string::npos);
}

TEST(ReportHtml, WarnsWhereTrackingWasUnsureAndWhenAJumpRestsOnLostFrames) {
  SyntheticAnalysisSpec spec;
  spec.lost_frames = {29, 30, 31};
  spec.unsure_frames = {5};
  const std::string html = ReportHtml(SyntheticAnalysis(spec), Page());
  EXPECT_NE(html.find("frames 29-31"), std::string::npos);
  EXPECT_NE(html.find("the athlete was lost"), std::string::npos);
  EXPECT_NE(html.find("frame 5 "), std::string::npos);
  EXPECT_NE(html.find("The flight holds 3 lost frames"), std::string::npos);
  const std::string clean = ReportHtml(SyntheticAnalysis(), Page());
  EXPECT_NE(clean.find("Tracking was sure in every frame."), std::string::npos);
  EXPECT_EQ(clean.find("lost frames:"), std::string::npos);
}

TEST(ReportHtml, ConfidenceCountsLostFramesAsZero) {
  SyntheticAnalysisSpec spec;
  spec.lost_frames = {};
  for (int k = 20; k <= 40; k += 2) spec.lost_frames.insert(k);  // 11 of the 21 flight frames
  const std::string html = ReportHtml(SyntheticAnalysis(spec), Page());
  // Flight confidence: 10 frames at 0.95 over 21 = 45 %: shown as poor.
  EXPECT_NE(html.find("<td class=\"conf poor\">45 %</td>"), std::string::npos);
}

TEST(ApexFrame, IsTheHighestComOfTheFlight) {
  const io::AnalysisFile a = SyntheticAnalysis();
  EXPECT_NEAR(static_cast<double>(ApexFrame(a, a.jumps[0])), 30.0, 1.0);
}

TEST(SvgPlot, NanBreaksTheLine) {
  SvgPlot plot;
  plot.series.push_back({"s", "#000", {0, 1, 2, 3, 4}, {0, 1, std::nan(""), 3, 4}, false, false});
  const std::string svg = SvgPlotText(plot);
  ASSERT_EQ(Count(svg, "<path d=\""), 1);
  const size_t start = svg.find("<path d=\"") + 9;
  const std::string d = svg.substr(start, svg.find('"', start) - start);
  EXPECT_EQ(Count(d, "M"), 2) << d;  // the pen is lifted once
  EXPECT_EQ(Count(d, "L"), 2) << d;
}

TEST(SvgPlot, EscapesText) {
  SvgPlot plot;
  plot.title = "<b>&";
  EXPECT_NE(SvgPlotText(plot).find("&lt;b&gt;&amp;"), std::string::npos);
}

TEST(Base64, MatchesRfc4648Vectors) {
  const auto b = [](std::string s) {
    return Base64(std::vector<unsigned char>(s.begin(), s.end()));
  };
  EXPECT_EQ(b(""), "");
  EXPECT_EQ(b("f"), "Zg==");
  EXPECT_EQ(b("fo"), "Zm8=");
  EXPECT_EQ(b("foo"), "Zm9v");
  EXPECT_EQ(b("foobar"), "Zm9vYmFy");
}

}  // namespace
}  // namespace takeoff::report
