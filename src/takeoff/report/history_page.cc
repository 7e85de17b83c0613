#include "takeoff/report/history_page.h"
#include "takeoff/report/text_format.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "takeoff/report/html_report.h"
#include "takeoff/report/svg_plot.h"

namespace takeoff::report {
namespace {

}  // namespace

std::string HistoryTable(const std::vector<HistoryJump>& jumps) {
  std::string text;
  char line[512];
  std::snprintf(line, sizeof line, "%-20s %-14s %-18s %8s %8s %7s %7s %8s %7s %7s %6s %5s  %s\n",
                "date", "athlete", "skill", "height_m", "flight_s", "angle", "speed", "distance",
                "salto", "twist", "split", "conf", "clip");
  text += line;
  for (const HistoryJump& h : jumps) {
    const io::JumpRecord& j = h.jump;
    std::snprintf(line, sizeof line,
                  "%-20s %-14s %-18s %8.3f %8.3f %7.1f %7.2f %8.3f %7.0f %7.0f %6.0f %4.0f%%  %s\n",
                  h.analysed_at.c_str(), h.athlete.c_str(),
                  std::string(io::SkillName(j.skill)).c_str(), j.height_m, j.flight_time_s,
                  j.takeoff_angle_deg, j.takeoff_speed_mps, j.distance_m, j.somersault_deg,
                  j.twist_deg, j.max_split_deg,
                  100.0 * std::min(h.takeoff_confidence, h.flight_confidence), h.clip.c_str());
    text += line;
  }
  return text;
}

std::string HistoryHtml(const std::vector<HistoryJump>& jumps, const std::string& title) {
  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<link rel=\"icon\" href=\"data:,\">\n<title>takeoff history: " +
      HtmlEscape(title) + "</title>\n<style>" + PageStyle() +
      "</style>\n</head>\n<body>\n<header><h1>" + HtmlEscape(title) +
      "</h1><div class=\"session\">Progression over " + std::to_string(jumps.size()) +
      " logged jumps</div></header>\n<main>\n";
  // Plots per skill, x = days since the first session.
  std::map<std::string, std::vector<const HistoryJump*>> by_skill;
  for (const HistoryJump& h : jumps)
    by_skill[std::string(io::SkillName(h.jump.skill))].push_back(&h);
  const int64_t t0 = jumps.empty() ? 0 : jumps.front().analysed_at_unix_s;
  for (const auto& [skill, list] : by_skill) {
    html += "<section class=\"skill-progress\" data-skill=\"" + HtmlEscape(skill) + "\"><h2>" +
            HtmlEscape(skill) + "</h2>";
    SvgPlot metres;
    metres.title = skill + ": height and distance";
    metres.x_label =
        "days since " + (jumps.empty() ? std::string() : jumps.front().analysed_at.substr(0, 10));
    metres.y_label = "metres";
    SvgSeries height{"height", "#1f77b4", {}, {}, false, true};
    SvgSeries distance{"distance", "#ff7f0e", {}, {}, false, true};
    SvgPlot angle;
    angle.title = skill + ": take-off angle";
    angle.x_label = metres.x_label;
    angle.y_label = "degrees";
    SvgSeries takeoff{"take-off angle", "#2ca02c", {}, {}, false, true};
    SvgSeries optimum{"optimum", "#d62728", {}, {}, true, true};
    for (const HistoryJump* h : list) {
      const double day = static_cast<double>(h->analysed_at_unix_s - t0) / 86400.0;
      height.x.push_back(day);
      height.y.push_back(h->jump.height_m);
      distance.x.push_back(day);
      distance.y.push_back(h->jump.distance_m);
      takeoff.x.push_back(day);
      takeoff.y.push_back(h->jump.takeoff_angle_deg);
      optimum.x.push_back(day);
      optimum.y.push_back(h->jump.optimum_angle_deg.value_or(std::nan("")));
    }
    metres.series = {height, distance};
    angle.series = {takeoff, optimum};
    html += SvgPlotText(metres) + SvgPlotText(angle) + "</section>\n";
  }
  html +=
      "<section><h2>Every jump</h2><table><tr><th>date</th><th>athlete</th><th>skill</th>"
      "<th>height</th><th>flight</th><th>angle</th><th>speed</th><th>distance</th>"
      "<th>somersault</th><th>twist</th><th>split</th><th>clip</th></tr>\n";
  for (const HistoryJump& h : jumps) {
    const io::JumpRecord& j = h.jump;
    html += "<tr><td>" + HtmlEscape(h.analysed_at) + "</td><td>" + HtmlEscape(h.athlete) +
            "</td><td>" + HtmlEscape(std::string(io::SkillName(j.skill))) + "</td><td>" +
            FormatNumber("%.3f m", j.height_m) + "</td><td>" + FormatNumber("%.3f s", j.flight_time_s) + "</td><td>" +
            FormatNumber("%.1f deg", j.takeoff_angle_deg) + "</td><td>" +
            FormatNumber("%.2f m/s", j.takeoff_speed_mps) + "</td><td>" + FormatNumber("%.3f m", j.distance_m) +
            "</td><td>" + FormatNumber("%.0f", j.somersault_deg) + "</td><td>" + FormatNumber("%.0f", j.twist_deg) +
            "</td><td>" + FormatNumber("%.0f", j.max_split_deg) + "</td><td><code>" + HtmlEscape(h.clip) +
            "</code></td></tr>\n";
  }
  html += "</table></section>\n</main>\n</body>\n</html>\n";
  return html;
}

}  // namespace takeoff::report
