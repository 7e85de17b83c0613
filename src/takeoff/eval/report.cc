#include "takeoff/eval/report.h"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string_view>
#include <vector>

#include "takeoff/io/atomic_file.h"

namespace takeoff::eval {
namespace {

using Json = nlohmann::ordered_json;

std::string Format(std::optional<double> value, int decimals) {
  if (!value) return "-";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, *value);
  return buffer;
}

std::string Percent(std::optional<double> value) {
  if (!value) return "-";
  return Format(100.0 * *value, 1) + "%";
}

// Renders rows of cells as a left-aligned first column and right-aligned others.
std::string Table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<size_t> widths;
  for (const auto& row : rows) {
    widths.resize(std::max(widths.size(), row.size()), 0);
    for (size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
  }
  std::string out;
  for (const auto& row : rows) {
    for (size_t c = 0; c < row.size(); ++c) {
      const std::string pad(widths[c] - row[c].size(), ' ');
      if (c > 0) out += "  ";
      out += c == 0 ? row[c] + pad : pad + row[c];
    }
    while (!out.empty() && out.back() == ' ') out.pop_back();
    out += '\n';
  }
  return out;
}

std::vector<std::string> SummaryRow(const std::string& name, const ClipSummary& s,
                                    const std::string& jumps) {
  return {name,
          Percent(s.fraction_tracked),
          Format(s.error_2d_px, 2),
          Percent(s.pck),
          Format(s.mpjpe_mm, 1),
          Format(s.pa_mpjpe_mm, 1),
          Format(s.com_error_mm, 1),
          Format(s.knee_rmse_deg, 2),
          Format(s.hip_rmse_deg, 2),
          Format(s.elbow_rmse_deg, 2),
          Format(s.shoulder_rmse_deg, 2),
          jumps,
          Percent(s.skill_accuracy),
          Percent(s.phase_recall),
          Format(s.phase_error_frames, 2)};
}

Json OptionalJson(std::optional<double> value) {
  return value ? Json(*value) : Json(nullptr);
}

Json SummaryJson(const ClipSummary& s) {
  Json j;
  j["fraction_tracked"] = OptionalJson(s.fraction_tracked);
  j["error_2d_px"] = OptionalJson(s.error_2d_px);
  j["pck"] = OptionalJson(s.pck);
  j["mpjpe_mm"] = OptionalJson(s.mpjpe_mm);
  j["pa_mpjpe_mm"] = OptionalJson(s.pa_mpjpe_mm);
  j["com_error_mm"] = OptionalJson(s.com_error_mm);
  j["knee_rmse_deg"] = OptionalJson(s.knee_rmse_deg);
  j["hip_rmse_deg"] = OptionalJson(s.hip_rmse_deg);
  j["elbow_rmse_deg"] = OptionalJson(s.elbow_rmse_deg);
  j["shoulder_rmse_deg"] = OptionalJson(s.shoulder_rmse_deg);
  j["jump_recall"] = OptionalJson(s.jump_recall);
  j["skill_accuracy"] = OptionalJson(s.skill_accuracy);
  j["phase_recall"] = OptionalJson(s.phase_recall);
  j["phase_error_frames"] = OptionalJson(s.phase_error_frames);
  Json mae = Json::object();
  for (int m = 0; m < kNumJumpMetrics; ++m) {
    mae[std::string(kJumpMetricNames[m])] = OptionalJson(s.jump_metric_mae[m]);
  }
  j["jump_metric_mae"] = mae;
  return j;
}

Json ClipJson(const ClipEval& c) {
  Json j;
  j["clip"] = c.clip;
  j["result_present"] = c.result_present;
  j["num_truth_frames"] = c.num_truth_frames;
  j["num_tracked_frames"] = c.num_tracked_frames;
  j["num_truth_jumps"] = c.num_truth_jumps;
  j["num_result_jumps"] = c.num_result_jumps;
  j["num_matched_jumps"] = c.num_matched_jumps;
  j["summary"] = SummaryJson(c.summary);
  Json jumps = Json::array();
  for (const JumpEval& e : c.jumps) {
    Json jj;
    jj["truth_index"] = e.truth_index;
    jj["result_index"] = e.result_index ? Json(*e.result_index) : Json(nullptr);
    jj["truth_skill"] = std::string(io::SkillName(e.truth_skill));
    jj["result_skill"] =
        e.result_skill ? Json(std::string(io::SkillName(*e.result_skill))) : Json(nullptr);
    jj["skill_match"] = e.skill_match;
    Json errors = Json::object();
    for (int m = 0; m < kNumJumpMetrics; ++m) {
      errors[std::string(kJumpMetricNames[m])] = OptionalJson(e.errors[m]);
    }
    jj["errors"] = errors;
    jumps.push_back(jj);
  }
  j["jumps"] = jumps;
  Json phases = Json::array();
  for (const PhaseBoundaryEval& b : c.phase_boundaries) {
    Json jb;
    jb["truth_frame"] = b.truth_frame;
    jb["from"] = std::string(io::PhaseName(b.from));
    jb["to"] = std::string(io::PhaseName(b.to));
    jb["error_frames"] = b.error_frames ? Json(*b.error_frames) : Json(nullptr);
    phases.push_back(jb);
  }
  j["phase_boundaries"] = phases;
  return j;
}

}  // namespace

std::string FormatReportTable(const EvalReport& report) {
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"clip", "tracked", "2D px", "PCK@5%", "MPJPE mm", "PA-MPJPE mm", "COM mm",
                  "knee deg", "hip deg", "elbow deg", "shoulder deg", "jumps", "skill",
                  "phases", "phase fr"});
  for (const ClipEval& c : report.clips) {
    std::string name = c.clip + (c.result_present ? "" : " (no result)");
    rows.push_back(SummaryRow(name, c.summary,
                              std::to_string(c.num_matched_jumps) + "/" +
                                  std::to_string(c.num_truth_jumps)));
  }
  int matched = 0;
  int total = 0;
  for (const ClipEval& c : report.clips) {
    matched += c.num_matched_jumps;
    total += c.num_truth_jumps;
  }
  rows.push_back(SummaryRow("mean", report.mean,
                            std::to_string(matched) + "/" + std::to_string(total)));
  std::string out = Table(rows);

  out += "\njump metric                   mean |error| over matched jumps\n";
  std::vector<std::vector<std::string>> metric_rows;
  for (int m = 0; m < kNumJumpMetrics; ++m) {
    metric_rows.push_back({std::string(kJumpMetricNames[m]), Format(report.mean.jump_metric_mae[m], 4)});
  }
  out += Table(metric_rows);

  std::vector<std::vector<std::string>> jump_rows;
  jump_rows.push_back({"clip", "jump", "truth skill", "result skill", "height_m err",
                       "flight_time_s err", "takeoff_angle_deg err", "takeoff_speed_mps err"});
  for (const ClipEval& c : report.clips) {
    for (const JumpEval& j : c.jumps) {
      const auto err = [&](std::string_view name) {
        const auto it = std::find(kJumpMetricNames.begin(), kJumpMetricNames.end(), name);
        return Format(j.errors[it - kJumpMetricNames.begin()], 4);
      };
      jump_rows.push_back({c.clip, std::to_string(j.truth_index),
                           std::string(io::SkillName(j.truth_skill)),
                           j.result_skill ? std::string(io::SkillName(*j.result_skill)) +
                                                (j.skill_match ? "" : " (wrong)")
                                          : "missed",
                           err("height_m"), err("flight_time_s"), err("takeoff_angle_deg"),
                           err("takeoff_speed_mps")});
    }
  }
  if (jump_rows.size() > 1) out += "\n" + Table(jump_rows);
  return out;
}

std::string ReportToJsonText(const EvalReport& report) {
  Json root;
  root["format"] = "takeoff-eval";
  root["version"] = 1;
  Json clips = Json::array();
  for (const ClipEval& c : report.clips) clips.push_back(ClipJson(c));
  root["clips"] = clips;
  root["mean"] = SummaryJson(report.mean);
  return root.dump(2) + "\n";
}

void WriteReportJson(const std::string& path, const EvalReport& report) {
  io::WriteFileAtomically(path, ReportToJsonText(report));
}

}  // namespace takeoff::eval
