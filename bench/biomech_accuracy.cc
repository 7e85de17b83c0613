// Accuracy of the biomechanics "from truth poses" (issue 7): for every clip
// folder D/<clip>/truth.json, feeds the truth keypoints and COM through
// pipeline::AnalyzePoses() and compares the jumps and phases it finds with
// the truth's (eval::EvaluateClip()). Verifies the biomechanics independently
// of the tracker. Prints one row per clip (the worst of its jumps), then the
// mean and the max of |error| over all truth jumps, and the floors
// (on the mean; the max is shown too). Two phase columns: "phase fr", the
// phases analysis.json carries (the recognizer's), and "bm phase fr",
// biomech's own LabelPhases() with the recognizer off.
//
// Usage: biomech_accuracy DEVSET_DIR [--skill-from-truth]   (e.g. out/devset)
// A missed truth jump, or a missed phase boundary, is counted and printed.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <map>
#include <tuple>
#include <optional>
#include <string>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/eval/clip_set.h"
#include "takeoff/eval/evaluate.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/pipeline/pose_analysis.h"

namespace {

namespace fs = std::filesystem;
using takeoff::eval::kJumpMetricNames;

// The columns of the table: a jump metric (or phase boundaries), its unit
// scale and the floor in that unit.
struct Column {
  const char* title;
  const char* metric;  // kJumpMetricNames entry; nullptr for phases
  double scale;        // error unit → column unit
  bool relative;       // % of the truth value
  double floor;        // issue 7, "from truth poses"
};

constexpr Column kColumns[] = {
    {"height cm", "height_m", 100.0, false, 0.5},
    {"flight ms", "flight_time_s", 1000.0, false, 5.0},
    {"angle deg", "takeoff_angle_deg", 1.0, false, 0.5},
    {"speed %", "takeoff_speed_mps", 100.0, true, 1.0},
    {"dist cm", "distance_m", 100.0, false, 1.0},
    {"somer deg", "somersault_deg", 1.0, false, 2.0},
    {"twist deg", "twist_deg", 1.0, false, 2.0},
    {"split deg", "max_split_deg", 1.0, false, 1.0},
    {"phase fr", nullptr, 1.0, false, 1.0},
    {"bm phase fr", nullptr, 1.0, false, 1.0},
};
constexpr int kNumColumns = static_cast<int>(std::size(kColumns));
// The two phase columns: the phases analysis.json carries (the recognizer's,
// on biomech's take-off and landing frames), and biomech's own LabelPhases()
// (the recognizer off).
constexpr int kRecognizerPhaseColumn = kNumColumns - 2;
constexpr int kBiomechPhaseColumn = kNumColumns - 1;

int MetricIndex(const char* name) {
  for (int i = 0; i < takeoff::eval::kNumJumpMetrics; ++i) {
    if (kJumpMetricNames[i] == name) return i;
  }
  throw takeoff::LogicError(std::string("no jump metric ") + name);
}

struct Errors {
  std::vector<std::vector<double>> values = std::vector<std::vector<double>>(kNumColumns);
  void Add(int column, double value) { values[column].push_back(value); }
  std::optional<double> Max(int column) const {
    if (values[column].empty()) return std::nullopt;
    return *std::max_element(values[column].begin(), values[column].end());
  }
  std::optional<double> Mean(int column) const {
    if (values[column].empty()) return std::nullopt;
    double sum = 0;
    for (double v : values[column]) sum += v;
    return sum / values[column].size();
  }
};

void PrintCell(std::optional<double> value) {
  if (value) {
    std::printf(" %10.3f", *value);
  } else {
    std::printf(" %10s", "-");
  }
}

void PrintHeader() {
  std::printf("%-26s %6s", "clip", "jumps");
  for (const Column& c : kColumns) std::printf(" %10s", c.title);
  std::printf(" %8s\n", "ms");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(stderr, "usage: biomech_accuracy DEVSET_DIR\n");
    return 2;
  }
  try {
    const fs::path root = argv[1];
    std::vector<fs::path> clips;
    for (const auto& entry : fs::directory_iterator(root)) {
      if (entry.is_directory() && fs::exists(entry.path() / takeoff::eval::kTruthFileName)) {
        clips.push_back(entry.path());
      }
    }
    std::sort(clips.begin(), clips.end());
    if (clips.empty()) throw takeoff::InputError("no <clip>/truth.json under " + root.string());

    std::printf("biomechanics from truth poses: |result - truth| per clip (worst jump)\n");
    PrintHeader();
    Errors all;
    int num_truth_jumps = 0, num_matched = 0, num_boundaries = 0, num_boundaries_found = 0;
    double total_ms = 0;
    const takeoff::eval::EvalOptions eval_options;
    const takeoff::pipeline::PoseAnalysisOptions options;
    takeoff::pipeline::PoseAnalysisOptions biomech_options;
    biomech_options.recognize_skills = false;
    int num_own_boundaries = 0, num_own_boundaries_found = 0;
    std::map<std::string, std::tuple<int, int, double, double>> own_by_transition;
    for (const fs::path& clip : clips) {
      const takeoff::io::AnalysisFile truth =
          takeoff::eval::ReadTruthFile((clip / takeoff::eval::kTruthFileName).string());
      const auto start = std::chrono::steady_clock::now();
      const takeoff::pipeline::PoseAnalysis result =
          takeoff::pipeline::AnalyzePoses(truth, options);
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      total_ms += ms;
      const takeoff::eval::ClipEval eval =
          takeoff::eval::EvaluateClip(truth, result.analysis, eval_options, clip.filename());
      Errors row;
      for (const takeoff::eval::JumpEval& jump : eval.jumps) {
        ++num_truth_jumps;
        if (!jump.result_index) continue;
        ++num_matched;
        const takeoff::io::JumpRecord& truth_jump = truth.jumps.at(jump.truth_index);
        for (int c = 0; c < kNumColumns; ++c) {
          if (kColumns[c].metric == nullptr) continue;
          const std::optional<double> error = jump.errors[MetricIndex(kColumns[c].metric)];
          if (!error) continue;
          double value = std::abs(*error) * kColumns[c].scale;
          if (kColumns[c].relative) value /= std::max(truth_jump.takeoff_speed_mps, 1e-9);
          row.Add(c, value);
          all.Add(c, value);
        }
      }
      for (const takeoff::eval::PhaseBoundaryEval& b : eval.phase_boundaries) {
        ++num_boundaries;
        if (!b.error_frames) continue;
        ++num_boundaries_found;
        row.Add(kRecognizerPhaseColumn, static_cast<double>(*b.error_frames));
        all.Add(kRecognizerPhaseColumn, static_cast<double>(*b.error_frames));
      }
      const takeoff::pipeline::PoseAnalysis own =
          takeoff::pipeline::AnalyzePoses(truth, biomech_options);
      const takeoff::eval::ClipEval own_eval =
          takeoff::eval::EvaluateClip(truth, own.analysis, eval_options, clip.filename());
      for (const takeoff::eval::PhaseBoundaryEval& b : own_eval.phase_boundaries) {
        const std::string name = std::string(takeoff::io::PhaseName(b.from)) + "->" +
                                 std::string(takeoff::io::PhaseName(b.to));
        auto& [count, found, sum, worst] = own_by_transition[name];
        ++count;
        if (b.error_frames) {
          ++found;
          sum += static_cast<double>(*b.error_frames);
          worst = std::max(worst, static_cast<double>(*b.error_frames));
        }
        ++num_own_boundaries;
        if (!b.error_frames) continue;
        ++num_own_boundaries_found;
        row.Add(kBiomechPhaseColumn, static_cast<double>(*b.error_frames));
        all.Add(kBiomechPhaseColumn, static_cast<double>(*b.error_frames));
      }
      char jumps[32];
      std::snprintf(jumps, sizeof(jumps), "%d/%d", eval.num_matched_jumps, eval.num_truth_jumps);
      std::printf("%-26s %6s", clip.filename().c_str(), jumps);
      for (int c = 0; c < kNumColumns; ++c) PrintCell(row.Max(c));
      std::printf(" %8.2f\n", ms);
    }
    std::printf("%-26s %6s", "mean", "");
    for (int c = 0; c < kNumColumns; ++c) PrintCell(all.Mean(c));
    std::printf(" %8.2f\n", total_ms / clips.size());
    std::printf("%-26s %6s", "max", "");
    for (int c = 0; c < kNumColumns; ++c) PrintCell(all.Max(c));
    std::printf("\n%-26s %6s", "floor (issue 7)", "");
    for (int c = 0; c < kNumColumns; ++c) std::printf(" %10.3f", kColumns[c].floor);
    std::printf("\n%-26s %6s", "mean within floor", "");
    int misses = 0;
    for (int c = 0; c < kNumColumns; ++c) {
      const std::optional<double> mean = all.Mean(c);
      const bool ok = mean && *mean <= kColumns[c].floor;
      misses += ok ? 0 : 1;
      std::printf(" %10s", ok ? "yes" : "NO");
    }
    std::printf("\n%-26s %6s", "max within floor", "");
    for (int c = 0; c < kNumColumns; ++c) {
      const std::optional<double> max = all.Max(c);
      std::printf(" %10s", max && *max <= kColumns[c].floor ? "yes" : "NO");
    }
    std::printf(
        "\njumps found %d/%d, phase boundaries found %d/%d (biomech's own %d/%d), "
        "columns whose mean is over the floor %d\n",
        num_matched, num_truth_jumps, num_boundaries_found, num_boundaries,
        num_own_boundaries_found, num_own_boundaries, misses);
    std::printf("biomech's own phase boundaries (mean / max frames, found):");
    for (const auto& [name, stats] : own_by_transition) {
      const auto& [count, found, sum, worst] = stats;
      std::printf(" %s %.2f / %.0f (%d/%d)", name.c_str(), found > 0 ? sum / found : 0.0, worst,
                  found, count);
    }
    std::printf("\n");
    return 0;
  } catch (const takeoff::Error& e) {
    std::fprintf(stderr, "biomech_accuracy: %s\n", e.what());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "biomech_accuracy: %s\n", e.what());
    return 1;
  }
}
