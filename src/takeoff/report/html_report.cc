#include "takeoff/report/html_report.h"
#include "takeoff/report/text_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "takeoff/core/error.h"
#include "takeoff/core/version.h"
#include "takeoff/motion/motion_vector.h"
#include "takeoff/report/analysis_series.h"
#include "takeoff/report/history.h"
#include "takeoff/report/svg_plot.h"

namespace takeoff::report {
namespace {

std::string ConfidenceCell(double c) {
  const char* level = c >= 0.8 ? "good" : c >= 0.5 ? "fair" : "poor";
  return std::string("<td class=\"conf ") + level + "\">" + FormatNumber("%.0f %%", c * 100.0) + "</td>";
}

// One row of a jump card: formats.md field, value with unit, confidence.
std::string MetricRow(const std::string& field, const std::string& value, double confidence,
                      const std::string& meaning) {
  return "<tr><th><code>" + HtmlEscape(field) + "</code></th><td class=\"value\">" +
         HtmlEscape(value) + "</td>" + ConfidenceCell(confidence) + "<td class=\"meaning\">" +
         HtmlEscape(meaning) + "</td></tr>\n";
}

std::string Image(const KeyFrameImage& image, const std::string& caption, double fps) {
  std::string html = "<figure class=\"key-frame\">";
  if (image.jpeg.empty()) {
    html += "<div class=\"missing\">no picture (frame " + std::to_string(image.frame) +
            " is not in the video)</div>";
  } else {
    html += "<img alt=\"" + HtmlEscape(caption) + "\" src=\"data:image/jpeg;base64," +
            Base64(image.jpeg) + "\">";
  }
  html += "<figcaption>" + HtmlEscape(caption) + " &middot; frame " + std::to_string(image.frame) +
          FormatNumber(" &middot; %.2f s", static_cast<double>(image.frame) / fps) +
          "</figcaption></figure>";
  return html;
}

std::vector<double> Times(int64_t n, double fps) {
  std::vector<double> t(static_cast<size_t>(n));
  for (int64_t k = 0; k < n; ++k) t[static_cast<size_t>(k)] = static_cast<double>(k) / fps;
  return t;
}

// Shaded flights and lost stretches, take-off and landing markers, from
// frame `first` to `last`.
void AddEvents(const io::AnalysisFile& analysis, const std::vector<UnsureStretch>& unsure,
               SvgPlot* plot) {
  const double fps = analysis.video.fps;
  for (size_t n = 0; n < analysis.jumps.size(); ++n) {
    const io::JumpRecord& j = analysis.jumps[n];
    plot->bands.push_back({j.takeoff_time_s, j.landing_time_s, "rgba(44,160,44,0.12)"});
    plot->markers.push_back({j.takeoff_time_s, "take-off " + std::to_string(n + 1), "#2a7"});
    plot->markers.push_back({j.landing_time_s, "landing", "#a52"});
  }
  for (const UnsureStretch& s : unsure) {
    plot->bands.push_back({(static_cast<double>(s.first_frame) - 0.5) / fps,
                           (static_cast<double>(s.last_frame) + 0.5) / fps,
                           s.lost ? "rgba(220,0,0,0.18)" : "rgba(255,150,0,0.15)"});
  }
}

std::string WhatIfPlot(const io::JumpRecord& j, int number) {
  SvgPlot plot;
  plot.title = "Jump " + std::to_string(number) + ": what if the take-off angle changed";
  plot.x_label = "take-off angle (deg)";
  plot.y_label = "metres";
  SvgSeries height{"height (same speed)", "#1f77b4", {}, {}, false, false};
  SvgSeries distance{"distance (same speed)", "#ff7f0e", {}, {}, false, false};
  for (const io::WhatIfRecord& row : j.what_if) {
    height.x.push_back(row.takeoff_angle_deg);
    height.y.push_back(row.height_m);
    distance.x.push_back(row.takeoff_angle_deg);
    distance.y.push_back(row.distance_m);
  }
  plot.series.push_back(height);
  plot.series.push_back(distance);
  if (!j.what_if_tradeoff.empty()) {
    SvgSeries th{"height (speed trade-off)", "#1f77b4", {}, {}, true, false};
    SvgSeries td{"distance (trade-off)", "#ff7f0e", {}, {}, true, false};
    for (const io::TradeoffWhatIfRecord& row : j.what_if_tradeoff) {
      th.x.push_back(row.outcome.takeoff_angle_deg);
      th.y.push_back(row.outcome.height_m);
      td.x.push_back(row.outcome.takeoff_angle_deg);
      td.y.push_back(row.outcome.distance_m);
    }
    plot.series.push_back(th);
    plot.series.push_back(td);
  }
  plot.markers.push_back({j.takeoff_angle_deg, FormatNumber("actual %.1f", j.takeoff_angle_deg), "#333"});
  plot.points.push_back({j.takeoff_angle_deg, j.height_m, "this jump", "#333"});
  if (j.optimum_angle_deg) {
    plot.markers.push_back(
        {*j.optimum_angle_deg, FormatNumber("optimum %.1f", *j.optimum_angle_deg), "#d62728"});
    // The optimum on both same-speed curves (linear interpolation between rows).
    for (const SvgSeries* s : {&plot.series[0], &plot.series[1]}) {
      for (size_t i = 1; i < s->x.size(); ++i) {
        const double a = s->x[i - 1], b = s->x[i];
        if ((*j.optimum_angle_deg - a) * (*j.optimum_angle_deg - b) <= 0.0 && b != a) {
          const double t = (*j.optimum_angle_deg - a) / (b - a);
          const double y = s->y[i - 1] + t * (s->y[i] - s->y[i - 1]);
          plot.points.push_back({*j.optimum_angle_deg, y, FormatNumber("optimum %.2f m", y), "#d62728"});
          break;
        }
      }
    }
  }
  return SvgPlotText(plot);
}

}  // namespace

void HtmlReportOptions::Check() const {
  CheckOption(min_confidence >= 0.0 && min_confidence <= 1.0, "min_confidence", min_confidence,
              "0 <= min_confidence <= 1");
  smoothing.Check();
}

std::string Base64(const std::vector<unsigned char>& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const uint32_t v = (bytes[i] << 16) | (bytes[i + 1] << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const uint32_t v = bytes[i] << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const uint32_t v = (bytes[i] << 16) | (bytes[i + 1] << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

const std::string& PageStyle() {
  static const std::string style = R"css(
body { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; margin: 0; background: #f3f4f6; color: #1d2430; }
header { background: #1d2b44; color: #fff; padding: 18px 28px; }
header h1 { margin: 0 0 6px 0; font-size: 26px; }
header .session { opacity: 0.9; font-size: 14px; }
main { max-width: 1100px; margin: 0 auto; padding: 18px; }
section { background: #fff; border-radius: 8px; box-shadow: 0 1px 3px rgba(0,0,0,0.15); padding: 16px 20px; margin: 0 0 18px 0; }
h2 { margin: 0 0 10px 0; font-size: 20px; }
h3 { font-size: 16px; margin: 14px 0 6px 0; }
table { border-collapse: collapse; width: 100%; font-size: 14px; }
th, td { text-align: left; padding: 4px 8px; border-bottom: 1px solid #e5e7eb; vertical-align: top; }
td.value { font-variant-numeric: tabular-nums; white-space: nowrap; font-weight: bold; }
td.meaning { color: #555; font-size: 13px; }
td.conf { white-space: nowrap; font-variant-numeric: tabular-nums; }
td.conf.good { color: #137333; } td.conf.fair { color: #b06000; } td.conf.poor { color: #c5221f; font-weight: bold; }
.facts { display: grid; grid-template-columns: repeat(auto-fill, minmax(300px, 1fr)); gap: 6px 18px; font-size: 14px; }
.facts b { display: inline-block; min-width: 110px; color: #555; font-weight: normal; }
.warnings { background: #fff4e5; border-left: 5px solid #f29900; padding: 8px 14px; margin: 8px 0; }
.warnings li { margin: 3px 0; }
.ok { color: #137333; }
.key-frames { display: flex; gap: 10px; flex-wrap: wrap; }
figure.key-frame { margin: 0; flex: 1 1 260px; }
figure.key-frame img { width: 100%; border-radius: 4px; display: block; }
figure.key-frame .missing { background: #eee; padding: 40px 10px; text-align: center; color: #777; }
figcaption { font-size: 13px; color: #444; margin-top: 3px; }
.jump-card h2 .skill { color: #1d2b44; }
.advice { background: #e8f0fe; border-left: 5px solid #1a73e8; padding: 8px 14px; margin: 10px 0; }
svg.plot { width: 100%; height: auto; display: block; margin: 8px 0; }
svg.plot text { font-family: "DejaVu Sans", Helvetica, Arial, sans-serif; }
svg.plot .plot-title { font-size: 14px; font-weight: bold; fill: #1d2430; }
svg.plot .tick { font-size: 11px; fill: #555; }
svg.plot .axis-label { font-size: 12px; fill: #333; }
svg.plot .legend { font-size: 11px; fill: #333; }
svg.plot .marker { font-size: 11px; }
footer { text-align: center; color: #777; font-size: 12px; padding: 10px 0 24px 0; }
)css";
  return style;
}

int64_t ApexFrame(const io::AnalysisFile& analysis, const io::JumpRecord& jump) {
  const FrameTable table(analysis);
  int64_t best = -1;
  double best_z = -1e300;
  for (int64_t k = jump.takeoff_frame; k <= jump.landing_frame; ++k) {
    const io::FrameRecord* frame = table.at(k);
    if (frame == nullptr || !UsablePose(*frame)) continue;
    if (frame->com->z() > best_z) {
      best_z = frame->com->z();
      best = k;
    }
  }
  return best >= 0 ? best : (jump.takeoff_frame + jump.landing_frame) / 2;
}

std::string ReportHtml(const io::AnalysisFile& analysis, const ReportPage& page,
                       const HtmlReportOptions& options) {
  options.Check();
  const double fps = analysis.video.fps;
  if (!(fps > 0.0) || !std::isfinite(fps)) {
    throw InputError("the analysis has no frame rate (video.fps = " + std::to_string(fps) + ")");
  }
  const FrameTable table(analysis);
  const int64_t n = table.num_frames();
  const BodySeries series = BodySeriesOf(analysis, table);
  const MotionSeries motion = ComputeMotionSeries(series, options.smoothing);
  const std::vector<UnsureStretch> unsure = UnsureStretches(table, options.min_confidence);
  const std::vector<double> t = Times(n, fps);
  const double nan = std::nan("");

  int64_t num_tracked = 0, num_unsure = 0;
  double confidence_sum = 0.0;
  for (int64_t k = 0; k < n; ++k) {
    const io::FrameRecord* frame = table.at(k);
    if (frame == nullptr || !UsablePose(*frame)) continue;
    ++num_tracked;
    confidence_sum += frame->confidence;
    if (frame->confidence < options.min_confidence) ++num_unsure;
  }

  const std::string title = "takeoff report: " + page.athlete_name;
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<link rel=\"icon\" href=\"data:,\">\n";
  html += "<title>" + HtmlEscape(title) + "</title>\n<style>" + PageStyle() +
          "</style>\n</head>\n<body>\n";
  html += "<header><h1>" + HtmlEscape(page.athlete_name) +
          "</h1><div class=\"session\">Session of " +
          HtmlEscape(UtcTimeText(page.analysed_at_unix_s)) + " &middot; clip <code>" +
          HtmlEscape(page.clip) + "</code> &middot; " + std::to_string(analysis.jumps.size()) +
          (analysis.jumps.size() == 1 ? " jump" : " jumps") + "</div></header>\n<main>\n";

  // Athlete and session.
  html += "<section class=\"session-card\"><h2>Athlete and session</h2><div class=\"facts\">";
  const auto fact = [&](const std::string& name, const std::string& value) {
    html += "<div><b>" + HtmlEscape(name) + "</b> " + HtmlEscape(value) + "</div>";
  };
  fact("athlete", page.athlete_name);
  fact("height", FormatNumber("%.2f m", analysis.athlete.height_m));
  fact("mass", FormatNumber("%.1f kg", analysis.athlete.mass_kg));
  fact("sex", std::string(io::SexName(analysis.athlete.sex)));
  fact("date", UtcTimeText(page.analysed_at_unix_s));
  fact("clip", page.clip);
  fact("video", std::to_string(analysis.video.width) + "x" + std::to_string(analysis.video.height) +
                    FormatNumber(", %.2f fps", fps));
  fact("duration",
       FormatNumber("%.2f s", static_cast<double>(n) / fps) + " (" + std::to_string(n) + " frames)");
  fact("tracked", std::to_string(num_tracked) + " of " + std::to_string(n) + " frames");
  fact("mean confidence", num_tracked ? FormatNumber("%.0f %%", 100.0 * confidence_sum / num_tracked) : "-");
  if (analysis.camera.pose) {
    fact("camera", FormatNumber("%.2f m high", analysis.camera.pose->height_m) +
                       FormatNumber(", pitch %.1f deg", analysis.camera.pose->pitch_deg));
  }
  fact("file", std::string(io::AnalysisFormatName(analysis.format)));
  html += "</div>\n";
  // Tracking warnings.
  std::vector<std::string> warnings;
  for (const UnsureStretch& s : unsure) {
    const std::string frames =
        s.first_frame == s.last_frame
            ? "frame " + std::to_string(s.first_frame)
            : "frames " + std::to_string(s.first_frame) + "-" + std::to_string(s.last_frame);
    warnings.push_back(
        frames + FormatNumber(" (%.2f", static_cast<double>(s.first_frame) / fps) +
        FormatNumber("-%.2f s): ", static_cast<double>(s.last_frame + 1) / fps) +
        (s.lost ? "the athlete was lost; nothing is shown or measured there"
                : FormatNumber("tracked with confidence below %.0f %%", options.min_confidence * 100.0)));
  }
  if (analysis.jumps.empty()) warnings.push_back("no jump was found in this clip");
  if (warnings.empty()) {
    html += "<p class=\"ok\">Tracking was sure in every frame.</p>";
  } else {
    html += "<div class=\"warnings\"><b>Where tracking was unsure</b><ul>";
    const size_t shown = std::min<size_t>(warnings.size(), 40);
    for (size_t i = 0; i < shown; ++i) html += "<li>" + HtmlEscape(warnings[i]) + "</li>";
    if (shown < warnings.size()) {
      html += "<li>and " + std::to_string(warnings.size() - shown) + " more stretches</li>";
    }
    html += "</ul></div>";
  }
  html += "</section>\n";

  // Overview plots: COM height and velocity, joint angles.
  {
    SvgPlot com;
    com.title = "Centre of mass height";
    com.x_label = "time (s)";
    com.y_label = "height (m)";
    SvgSeries z{"COM height", "#1f77b4", t, std::vector<double>(n, nan), false, false};
    for (int64_t k = 0; k < n; ++k) {
      const io::FrameRecord* frame = table.at(k);
      if (frame && UsablePose(*frame)) z.y[static_cast<size_t>(k)] = frame->com->z();
    }
    com.series.push_back(z);
    AddEvents(analysis, unsure, &com);

    SvgPlot velocity;
    velocity.title = "Centre of mass velocity";
    velocity.x_label = "time (s)";
    velocity.y_label = "velocity (m/s)";
    SvgSeries vz{"vertical", "#2ca02c", t, std::vector<double>(n, nan), false, false};
    SvgSeries vh{"horizontal speed", "#9467bd", t, std::vector<double>(n, nan), false, false};
    const int c = motion.layout.Com();
    const SignalDerivatives& d = motion.derivatives;
    for (int64_t k = 0; k < n; ++k) {
      if (!d.first_valid[static_cast<size_t>(k)]) continue;
      const auto col = static_cast<Eigen::Index>(k);
      vz.y[static_cast<size_t>(k)] = d.first(c + 2, col);
      vh.y[static_cast<size_t>(k)] = std::hypot(d.first(c, col), d.first(c + 1, col));
    }
    velocity.series.push_back(vz);
    velocity.series.push_back(vh);
    AddEvents(analysis, unsure, &velocity);

    SvgPlot angles;
    angles.title = "Main joint angles (flexion, split, trunk inclination)";
    angles.x_label = "time (s)";
    angles.y_label = "angle (deg)";
    struct Angle {
      const char* name;   // joint_angles_deg key
      const char* label;  // legend
      const char* colour;
    };
    const std::vector<Angle> names = {
        {"l_knee_flexion", "left knee", "#1f77b4"}, {"r_knee_flexion", "right knee", "#aec7e8"},
        {"l_hip_flexion", "left hip", "#ff7f0e"},   {"r_hip_flexion", "right hip", "#ffbb78"},
        {"split_angle", "split", "#2ca02c"},        {"trunk_inclination", "trunk", "#d62728"}};
    for (const auto& [name, label, colour] : names) {
      SvgSeries s{label, colour, t, std::vector<double>(n, nan), false, false};
      for (int64_t k = 0; k < n; ++k) {
        const io::FrameRecord* frame = table.at(k);
        if (frame == nullptr || !UsablePose(*frame)) continue;
        const auto it = frame->joint_angles_deg.find(name);
        if (it != frame->joint_angles_deg.end()) s.y[static_cast<size_t>(k)] = it->second;
      }
      angles.series.push_back(s);
    }
    AddEvents(analysis, unsure, &angles);
    html += "<section class=\"plots\"><h2>The whole clip</h2>" + SvgPlotText(com) +
            SvgPlotText(velocity) + SvgPlotText(angles) +
            "<p class=\"meaning\">Green: flights; red: lost frames; orange: low confidence. "
            "Velocity: Savitzky&ndash;Golay derivative of the COM, never across a lost frame.</p>"
            "</section>\n";
  }

  // One card per jump.
  for (size_t i = 0; i < analysis.jumps.size(); ++i) {
    const io::JumpRecord& j = analysis.jumps[i];
    const int number = static_cast<int>(i) + 1;
    const JumpConfidence c = ConfidenceOf(j, table);
    html += "<section class=\"jump-card\" id=\"jump-" + std::to_string(number) + "\" data-jump=\"" +
            std::to_string(number) + "\">\n<h2>Jump " + std::to_string(number) +
            ": <span class=\"skill\">" + HtmlEscape(Pretty(io::SkillName(j.skill))) + "</span> " +
            FormatNumber("&middot; %.2f m high", j.height_m) + FormatNumber(" &middot; %.2f m far", j.distance_m) +
            "</h2>\n";
    std::vector<std::string> jump_warnings;
    const int64_t lost = j.num_lost_flight_frames.value_or(c.num_lost_flight_frames);
    if (j.rests_on_lost_frames.value_or(false) || lost > 0) {
      jump_warnings.push_back("The flight holds " + std::to_string(lost) +
                              " lost frames: height, distance, rotation and split rest on them "
                              "and are less certain than they look.");
    }
    if (c.takeoff < options.min_confidence) {
      jump_warnings.push_back(
          FormatNumber("Take-off frames were tracked with only %.0f %% confidence: ", c.takeoff * 100) +
          "take-off speed and angle are unsure.");
    }
    if (c.flight < options.min_confidence) {
      jump_warnings.push_back(
          FormatNumber("The flight was tracked with only %.0f %% confidence.", c.flight * 100));
    }
    if (j.skill == io::Skill::kUnknown) {
      jump_warnings.push_back("The skill was not recognised.");
    }
    if (!jump_warnings.empty()) {
      html += "<div class=\"warnings\"><ul>";
      for (const std::string& w : jump_warnings) html += "<li>" + HtmlEscape(w) + "</li>";
      html += "</ul></div>\n";
    }
    if (j.advice) html += "<div class=\"advice\">" + HtmlEscape(*j.advice) + "</div>\n";

    if (i < page.key_frames.size()) {
      const JumpKeyFrames& k = page.key_frames[i];
      html += "<div class=\"key-frames\">" + Image(k.takeoff, "take-off", fps) +
              Image(k.apex, "apex", fps) + Image(k.landing, "landing", fps) + "</div>\n";
    }

    html +=
        "<h3>Metrics</h3><table class=\"metrics\"><tr><th>field</th><th>value</th>"
        "<th>confidence</th><th>meaning</th></tr>\n";
    const double frames_conf = std::min(c.takeoff, c.flight);
    html += MetricRow("skill", std::string(io::SkillName(j.skill)), c.skill, "recognised skill");
    html += MetricRow("skill_confidence", FormatNumber("%.2f", j.skill_confidence), c.skill,
                      "the recogniser's belief, 0..1");
    html += MetricRow("start_frame", std::to_string(j.start_frame), frames_conf,
                      "first frame of the jump");
    html += MetricRow("takeoff_frame", std::to_string(j.takeoff_frame), c.takeoff,
                      "last frame with a foot on the floor before the flight");
    html += MetricRow("landing_frame", std::to_string(j.landing_frame), c.flight,
                      "first frame with a foot on the floor after it");
    html +=
        MetricRow("end_frame", std::to_string(j.end_frame), frames_conf, "last frame of the jump");
    html += MetricRow("takeoff_time_s", FormatNumber("%.3f s", j.takeoff_time_s), c.takeoff,
                      "instant of leaving the floor");
    html += MetricRow("landing_time_s", FormatNumber("%.3f s", j.landing_time_s), c.flight,
                      "instant of touching the floor");
    html += MetricRow("flight_time_s", FormatNumber("%.3f s", j.flight_time_s), c.flight, "time in the air");
    html += MetricRow("takeoff_velocity_mps",
                      FormatNumber("(%.2f, ", j.takeoff_velocity_mps.x()) +
                          FormatNumber("%.2f, ", j.takeoff_velocity_mps.y()) +
                          FormatNumber("%.2f) m/s", j.takeoff_velocity_mps.z()),
                      c.takeoff, "COM velocity at take-off, world x, y, z");
    html += MetricRow("takeoff_speed_mps", FormatNumber("%.2f m/s", j.takeoff_speed_mps), c.takeoff,
                      "COM speed at take-off");
    html += MetricRow("takeoff_angle_deg", FormatNumber("%.1f deg", j.takeoff_angle_deg), c.takeoff,
                      "angle of the take-off velocity above the horizontal");
    html += MetricRow("height_m", FormatNumber("%.3f m", j.height_m), c.flight,
                      "rise of the COM from take-off to the apex");
    html += MetricRow("height_from_flight_time_m", FormatNumber("%.3f m", j.height_from_flight_time_m),
                      c.flight, "g t^2 / 8 from the flight time");
    html += MetricRow("com_peak_height_m", FormatNumber("%.3f m", j.com_peak_height_m), c.flight,
                      "COM height above the floor at the apex");
    html += MetricRow("distance_m", FormatNumber("%.3f m", j.distance_m), c.flight,
                      "horizontal COM displacement, take-off to landing");
    html += MetricRow("somersault_deg", FormatNumber("%.0f deg", j.somersault_deg), c.flight,
                      "rotation about the lateral axis in flight (+ backward)");
    html += MetricRow("twist_deg", FormatNumber("%.0f deg", j.twist_deg), c.flight,
                      "rotation about the longitudinal axis (+ to the left)");
    html += MetricRow("max_split_deg", FormatNumber("%.0f deg", j.max_split_deg), c.flight,
                      "largest angle between the thighs in flight");
    html += MetricRow("base_of_support_at_takeoff_m", FormatNumber("%.3f m", j.base_of_support_at_takeoff_m),
                      c.takeoff, "size of the base of support at take-off");
    if (j.optimum_angle_deg) {
      html += MetricRow("optimum_angle_deg", FormatNumber("%.1f deg", *j.optimum_angle_deg), c.takeoff,
                        "best take-off angle for this skill's goal (what-if)");
    }
    html += MetricRow("num_lost_flight_frames", std::to_string(lost), c.flight,
                      "lost frames between take-off and landing");
    html += "</table>\n";
    if (!j.what_if.empty()) html += "<h3>What if</h3>" + WhatIfPlot(j, number);

    // The jump's own window of the COM and angle plots.
    const int64_t first = std::max<int64_t>(0, j.start_frame);
    const int64_t last = std::min<int64_t>(n - 1, j.end_frame);
    if (last > first) {
      SvgPlot com;
      com.title = "Jump " + std::to_string(number) + ": COM height and vertical velocity";
      com.x_label = "time (s)";
      com.y_label = "m, m/s";
      SvgSeries z{"COM height (m)", "#1f77b4", {}, {}, false, false};
      SvgSeries vz{"vertical velocity (m/s)", "#2ca02c", {}, {}, false, false};
      for (int64_t k = first; k <= last; ++k) {
        const io::FrameRecord* frame = table.at(k);
        z.x.push_back(t[static_cast<size_t>(k)]);
        z.y.push_back(frame && UsablePose(*frame) ? frame->com->z() : nan);
        vz.x.push_back(t[static_cast<size_t>(k)]);
        vz.y.push_back(
            motion.derivatives.first_valid[static_cast<size_t>(k)]
                ? motion.derivatives.first(motion.layout.Com() + 2, static_cast<Eigen::Index>(k))
                : nan);
      }
      com.series = {z, vz};
      com.bands.push_back({j.takeoff_time_s, j.landing_time_s, "rgba(44,160,44,0.12)"});
      com.markers.push_back({j.takeoff_time_s, "take-off", "#2a7"});
      com.markers.push_back({j.landing_time_s, "landing", "#a52"});
      html += SvgPlotText(com);
    }
    html += "</section>\n";
  }
  html += "</main>\n<footer>takeoff " + std::string(kVersion) +
          " &middot; confidences: mean "
          "tracking confidence of the frames a metric rests on (lost frames count 0); see "
          "docs/report.md"
          "</footer>\n</body>\n</html>\n";
  return html;
}

}  // namespace takeoff::report
