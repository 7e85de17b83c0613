// Accuracy of the biomechanics (issue 7), two columns side by side.
//
// "From truth poses": for every clip folder D/<clip>/truth.json, feeds the
// truth keypoints and COM through pipeline::AnalyzePoses() and compares the
// jumps and phases it finds with the truth's (eval::EvaluateClip()).
// Verifies the biomechanics independently of the tracker.
//
// "From tracked poses" (with --analysis-dir A): A/<clip>/analysis.json, as
// bench/track_accuracy.sh writes them (out/track-bench/product/), is the
// tracker's output; the biomechanics is run again on its frames
// (AnalyzePoses() of today's code on the tracked keypoints, COM and
// confidences; the jumps the file holds are not used, they come from
// whatever biomech the tracker run linked), and the result is scored
// against the truth the same way. Each truth jump is matched to a result
// jump by eval's rule (docs/eval.md); misses are counted, never scored.
//
// Prints one row per clip (the worst of its jumps) per column, then a
// summary table: per measure the mean and max |error| over the authored
// clips' truth jumps for both columns, with the floors (judged on
// the mean). Clips whose name holds "mocap" (motion-capture truth, whose
// definitions differ: hand contact is contact, each arc a jump) are
// summarised apart and not judged. Extra rows: the somersault the angular
// momentum predicts (∫ L/I dt) against the truth and against the measured
// one, and, for the tracked column, what dominates the errors (take-off and
// landing instants, COM noise off the ballistic fit, jumps flagged
// low_confidence).
//
// Usage: biomech_accuracy DEVSET_DIR [--analysis-dir DIR] [--jumps]   (e.g. out/devset)
// --jumps adds a line per matched jump: its instants' errors and how they
// were found, height and speed errors, the fit. The other flags change
// JumpMetricsOptions for both columns (ablations): --feet-instants
// (com_instants = false), --min-fall-fraction, --min-kink-gain, --com-search-s,
// --stance-s; --no-camera-depth fits the tracked flight depth as it is
// (no camera, the older path) and --stance-depth-s sets the stance window
// that gives the flight its depth (StanceDepthOptions::window_s).

#include <algorithm>
#include <array>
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

// The columns of the per-clip table and the rows of the summary: a jump
// metric (or phase boundaries), its unit scale and the floors.
struct Column {
  const char* title;
  const char* metric;     // kJumpMetricNames entry; nullptr for phases
  double scale;           // error unit → column unit
  bool relative;          // % of the truth value
  double floor;           // issue 7, "from truth poses"
  double tracked_floor;   // issue 7, "from tracked poses"
};

constexpr Column kColumns[] = {
    {"height cm", "height_m", 100.0, false, 0.5, 2.0},
    {"flight ms", "flight_time_s", 1000.0, false, 5.0, 17.0},
    {"angle deg", "takeoff_angle_deg", 1.0, false, 0.5, 3.0},
    {"speed %", "takeoff_speed_mps", 100.0, true, 1.0, 5.0},
    {"dist cm", "distance_m", 100.0, false, 1.0, 5.0},
    {"somer deg", "somersault_deg", 1.0, false, 2.0, 15.0},
    {"twist deg", "twist_deg", 1.0, false, 2.0, 15.0},
    {"split deg", "max_split_deg", 1.0, false, 1.0, 8.0},
    {"phase fr", nullptr, 1.0, false, 1.0, 2.0},
    {"bm phase fr", nullptr, 1.0, false, 1.0, 2.0},
};
constexpr int kNumColumns = static_cast<int>(std::size(kColumns));
// The two phase columns: the phases analysis.json carries (the recognizer's,
// on biomech's take-off and landing frames), and biomech's own LabelPhases()
// (the recognizer off).
constexpr int kRecognizerPhaseColumn = kNumColumns - 2;
constexpr int kBiomechPhaseColumn = kNumColumns - 1;
// Rows beyond the floors (summary only).
enum Extra {
  kPredictedVsTruth,     // |∫L/I dt − truth somersault|, deg
  kMeasuredVsPredicted,  // |measured − predicted somersault|, deg
  kTakeoffInstant,       // |take-off instant error|, ms
  kLandingInstant,       // |landing instant error|, ms
  kFitResidual,          // RMS of the COM off the ballistic fit, cm
  kComError,             // |COM − truth COM| over the flight frames, cm
  kLowConfidence,        // jumps flagged low_confidence, 0/1 per jump
  kTakeoffSigned,        // take-off instant error, signed (− = early), ms
  kLandingSigned,        // landing instant error, signed (+ = late), ms
  kHeightSigned,         // height error, signed, cm
  kTakeoffEarly,         // take-off found early, 0/1 per jump
  kNumExtras,
};
constexpr const char* kExtraTitles[kNumExtras] = {
    "somersault from L vs truth deg", "somersault measured vs from L deg",
    "take-off instant ms",            "landing instant ms",
    "COM RMS off the fit cm",         "COM vs truth in flight cm",
    "jumps flagged low_confidence %",
    "take-off instant, signed ms",    "landing instant, signed ms",
    "height, signed cm",              "take-off found early %",
};
constexpr double kExtraScale[kNumExtras] = {1, 1, 1, 1, 1, 1, 100, 1, 1, 1, 100};

int MetricIndex(const char* name) {
  for (int i = 0; i < takeoff::eval::kNumJumpMetrics; ++i) {
    if (kJumpMetricNames[i] == name) return i;
  }
  throw takeoff::LogicError(std::string("no jump metric ") + name);
}

struct Values {
  std::vector<double> v;
  void Add(double x) { v.push_back(x); }
  std::optional<double> Max() const {
    if (v.empty()) return std::nullopt;
    return *std::max_element(v.begin(), v.end());
  }
  std::optional<double> Mean() const {
    if (v.empty()) return std::nullopt;
    double sum = 0;
    for (double x : v) sum += x;
    return sum / v.size();
  }
};

// Everything one source (truth or tracked poses) gives over a set of clips.
struct Errors {
  std::array<Values, kNumColumns> columns;
  std::array<Values, kNumExtras> extras;
  int truth_jumps = 0, matched_jumps = 0, boundaries = 0, boundaries_found = 0;
  int own_boundaries = 0, own_boundaries_found = 0, clips = 0, clips_with_result = 0;
  int spurious_jumps = 0;  // result jumps matched to no truth jump (phantom flights)
  std::map<std::string, std::tuple<int, int, double, double>> own_by_transition;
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

bool IsMocap(const fs::path& clip) {
  return clip.filename().string().find("mocap") != std::string::npos;
}

// Biomech on `poses`, scored against `truth`; adds to every accumulator in
// `sinks` and prints the clip's row.
// Whether to print one line per matched jump (--jumps).
bool g_print_jumps = false;
// Jump metric options of both columns (the defaults unless flags change them).
takeoff::JumpMetricsOptions g_metrics;
bool g_camera_depth = true;  // --no-camera-depth: the tracked depth in flight as it is

const char* MethodName(takeoff::InstantMethod method) {
  switch (method) {
    case takeoff::InstantMethod::kFlightParabola: return "feet";
    case takeoff::InstantMethod::kThresholdCrossing: return "threshold";
    case takeoff::InstantMethod::kComDeparture: return "com-departure";
    case takeoff::InstantMethod::kComKink: return "com-kink";
  }
  return "?";
}

void ScoreClip(const fs::path& clip, const takeoff::io::AnalysisFile& truth,
               const takeoff::io::AnalysisFile& poses, const std::vector<Errors*>& sinks) {
  const takeoff::eval::EvalOptions eval_options;
  takeoff::pipeline::PoseAnalysisOptions options;
  options.jumps.metrics = g_metrics;
  options.camera_depth = g_camera_depth;
  takeoff::pipeline::PoseAnalysisOptions biomech_options = options;
  biomech_options.recognize_skills = false;
  const auto start = std::chrono::steady_clock::now();
  const takeoff::pipeline::PoseAnalysis result = takeoff::pipeline::AnalyzePoses(poses, options);
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const takeoff::eval::ClipEval eval =
      takeoff::eval::EvaluateClip(truth, result.analysis, eval_options, clip.filename());
  Errors row;
  auto add = [&](int column, double value) {
    row.columns[column].Add(value);
    for (Errors* e : sinks) e->columns[column].Add(value);
  };
  auto extra = [&](int which, double value) {
    for (Errors* e : sinks) e->extras[which].Add(value * kExtraScale[which]);
  };
  // Truth COM by frame, for the COM error in flight.
  std::map<int64_t, Eigen::Vector3d> truth_com;
  for (const takeoff::io::FrameRecord& f : truth.frames) {
    if (f.com) truth_com[f.frame] = *f.com;
  }
  for (Errors* e : sinks) {
    ++e->clips;
    e->clips_with_result += 1;
    e->spurious_jumps += eval.num_result_jumps - eval.num_matched_jumps;
  }
  for (const takeoff::eval::JumpEval& jump : eval.jumps) {
    for (Errors* e : sinks) ++e->truth_jumps;
    if (!jump.result_index) continue;
    for (Errors* e : sinks) ++e->matched_jumps;
    const takeoff::io::JumpRecord& truth_jump = truth.jumps.at(jump.truth_index);
    const takeoff::io::JumpRecord& got = result.analysis.jumps.at(*jump.result_index);
    for (int c = 0; c < kNumColumns; ++c) {
      if (kColumns[c].metric == nullptr) continue;
      const std::optional<double> error = jump.errors[MetricIndex(kColumns[c].metric)];
      if (!error) continue;
      double value = std::abs(*error) * kColumns[c].scale;
      if (kColumns[c].relative) value /= std::max(truth_jump.takeoff_speed_mps, 1e-9);
      add(c, value);
    }
    if (const auto it = got.rotation.find("predicted_somersault_deg"); it != got.rotation.end()) {
      extra(kPredictedVsTruth, std::abs(it->second - truth_jump.somersault_deg));
      extra(kMeasuredVsPredicted, std::abs(got.somersault_deg - it->second));
    }
    if (const auto e = jump.errors[MetricIndex("takeoff_time_s")]) {
      extra(kTakeoffInstant, 1000.0 * std::abs(*e));
      extra(kTakeoffSigned, 1000.0 * *e);
      extra(kTakeoffEarly, *e < 0.0 ? 1.0 : 0.0);
    }
    if (const auto e = jump.errors[MetricIndex("landing_time_s")]) {
      extra(kLandingInstant, 1000.0 * std::abs(*e));
      extra(kLandingSigned, 1000.0 * *e);
    }
    if (const auto e = jump.errors[MetricIndex("height_m")]) extra(kHeightSigned, 100.0 * *e);
    const takeoff::JumpMetrics& m = result.jumps.jumps.at(*jump.result_index);
    extra(kFitResidual, 100.0 * m.flight_fit.rms_residual_m);
    extra(kLowConfidence, m.low_confidence ? 1.0 : 0.0);
    Values com;
    for (const takeoff::io::FrameRecord& f : poses.frames) {
      if (f.frame <= got.takeoff_frame || f.frame >= got.landing_frame || !f.com) continue;
      if (const auto it = truth_com.find(f.frame); it != truth_com.end()) {
        com.Add((*f.com - it->second).norm());
      }
    }
    if (const auto mean = com.Mean()) extra(kComError, 100.0 * *mean);
    if (g_print_jumps) {
      const double fps = 1.0 / std::max(poses.frames.size() > 1
                                             ? poses.frames[1].time_s - poses.frames[0].time_s
                                             : 1.0 / 30.0,
                                         1e-6);
      std::printf(
          "  jump %-24s take-off %+7.1f ms (%s) landing %+7.1f ms (%s) at %.0f fps | height "
          "%+6.1f cm speed %+5.2f m/s | fit rms %.1f cm, %d frames, %zu result jumps\n",
          clip.filename().c_str(), 1000.0 * (got.takeoff_time_s - truth_jump.takeoff_time_s),
          MethodName(m.takeoff_method), 1000.0 * (got.landing_time_s - truth_jump.landing_time_s),
          MethodName(m.landing_method), fps, 100.0 * (got.height_m - truth_jump.height_m),
          got.takeoff_speed_mps - truth_jump.takeoff_speed_mps,
          100.0 * m.flight_fit.rms_residual_m, m.flight_fit.num_samples,
          result.analysis.jumps.size());
    }
  }
  for (const takeoff::eval::PhaseBoundaryEval& b : eval.phase_boundaries) {
    for (Errors* e : sinks) ++e->boundaries;
    if (!b.error_frames) continue;
    for (Errors* e : sinks) ++e->boundaries_found;
    add(kRecognizerPhaseColumn, static_cast<double>(*b.error_frames));
  }
  const takeoff::pipeline::PoseAnalysis own =
      takeoff::pipeline::AnalyzePoses(poses, biomech_options);
  const takeoff::eval::ClipEval own_eval =
      takeoff::eval::EvaluateClip(truth, own.analysis, eval_options, clip.filename());
  for (const takeoff::eval::PhaseBoundaryEval& b : own_eval.phase_boundaries) {
    const std::string name = std::string(takeoff::io::PhaseName(b.from)) + "->" +
                             std::string(takeoff::io::PhaseName(b.to));
    for (Errors* e : sinks) {
      auto& [count, found, sum, worst] = e->own_by_transition[name];
      ++count;
      ++e->own_boundaries;
      if (b.error_frames) {
        ++found;
        ++e->own_boundaries_found;
        sum += static_cast<double>(*b.error_frames);
        worst = std::max(worst, static_cast<double>(*b.error_frames));
      }
    }
    if (b.error_frames) add(kBiomechPhaseColumn, static_cast<double>(*b.error_frames));
  }
  char jumps[32];
  std::snprintf(jumps, sizeof(jumps), "%d/%d", eval.num_matched_jumps, eval.num_truth_jumps);
  std::printf("%-26s %6s", clip.filename().c_str(), jumps);
  for (int c = 0; c < kNumColumns; ++c) PrintCell(row.columns[c].Max());
  std::printf(" %8.2f\n", ms);
}

// A truth clip with no tracked result: its jumps are all missed.
void CountMissingClip(const takeoff::io::AnalysisFile& truth, const std::vector<Errors*>& sinks) {
  for (Errors* e : sinks) {
    ++e->clips;
    e->truth_jumps += static_cast<int>(truth.jumps.size());
  }
}

void PrintMeanMax(const char* title, const Errors& e) {
  std::printf("%-26s %6s", (std::string(title) + " mean").c_str(), "");
  for (int c = 0; c < kNumColumns; ++c) PrintCell(e.columns[c].Mean());
  std::printf("\n%-26s %6s", (std::string(title) + " max").c_str(), "");
  for (int c = 0; c < kNumColumns; ++c) PrintCell(e.columns[c].Max());
  std::printf("\n");
}

// The side-by-side summary of the authored clips.
void PrintSummary(const Errors& truth, const Errors* tracked) {
  std::printf("\nsummary, authored clips (mean / max |error| over matched truth jumps; floors on "
              "the mean)\n");
  std::printf("%-36s %9s %9s %7s %4s", "measure", "truth mn", "truth mx", "floor", "ok");
  if (tracked) std::printf(" | %9s %9s %7s %4s", "track mn", "track mx", "floor", "ok");
  std::printf("\n");
  auto cell = [](std::optional<double> v) {
    if (v) {
      std::printf(" %9.3f", *v);
    } else {
      std::printf(" %9s", "-");
    }
  };
  int misses = 0, tracked_misses = 0;
  for (int c = 0; c < kNumColumns; ++c) {
    std::printf("%-36s", kColumns[c].title);
    const auto mean = truth.columns[c].Mean();
    const bool ok = mean && *mean <= kColumns[c].floor;
    misses += ok ? 0 : 1;
    cell(mean);
    cell(truth.columns[c].Max());
    std::printf(" %7.2f %4s", kColumns[c].floor, ok ? "yes" : "NO");
    if (tracked) {
      const auto t = tracked->columns[c].Mean();
      const bool tok = t && *t <= kColumns[c].tracked_floor;
      tracked_misses += tok ? 0 : 1;
      std::printf(" |");
      cell(t);
      cell(tracked->columns[c].Max());
      std::printf(" %7.2f %4s", kColumns[c].tracked_floor, tok ? "yes" : "NO");
    }
    std::printf("\n");
  }
  for (int x = 0; x < kNumExtras; ++x) {
    std::printf("%-36s", kExtraTitles[x]);
    cell(truth.extras[x].Mean());
    cell(truth.extras[x].Max());
    std::printf(" %7s %4s", "", "");
    if (tracked) {
      std::printf(" |");
      cell(tracked->extras[x].Mean());
      cell(tracked->extras[x].Max());
    }
    std::printf("\n");
  }
  std::printf("%-36s %9d/%-9d %12s", "jumps found / truth jumps", truth.matched_jumps,
              truth.truth_jumps, "");
  if (tracked) {
    std::printf(" | %9d/%-9d (%d missed; %d of %d clips have a result)", tracked->matched_jumps,
                tracked->truth_jumps, tracked->truth_jumps - tracked->matched_jumps,
                tracked->clips_with_result, tracked->clips);
  }
  std::printf("\n%-36s %9d %22s", "spurious jumps (matched to none)", truth.spurious_jumps, "");
  if (tracked) std::printf(" | %9d", tracked->spurious_jumps);
  std::printf("\n%-36s %9d/%-9d %12s", "phase boundaries found", truth.boundaries_found,
              truth.boundaries, "");
  if (tracked) std::printf(" | %9d/%-9d", tracked->boundaries_found, tracked->boundaries);
  std::printf("\nrows whose mean is over the floor: from truth %d", misses);
  if (tracked) std::printf(", from tracked %d", tracked_misses);
  std::printf("\nbiomech's own phase boundaries from truth (mean / max frames, found):");
  for (const auto& [name, stats] : truth.own_by_transition) {
    const auto& [count, found, sum, worst] = stats;
    std::printf(" %s %.2f / %.0f (%d/%d)", name.c_str(), found > 0 ? sum / found : 0.0, worst,
                found, count);
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
    std::fprintf(stderr, "usage: biomech_accuracy DEVSET_DIR [--analysis-dir DIR] [--jumps] [--feet-instants] [--min-fall-fraction F] [--min-kink-gain G] [--com-search-s S] [--stance-s S] [--no-camera-depth] [--stance-depth-s S]\n");
    return 2;
  }
  try {
    const fs::path root = argv[1];
    std::optional<fs::path> analysis_dir;
    for (int a = 2; a < argc; ++a) {
      if (std::strcmp(argv[a], "--analysis-dir") == 0 && a + 1 < argc) {
        analysis_dir = argv[++a];
      } else if (std::strcmp(argv[a], "--jumps") == 0) {
        g_print_jumps = true;
      } else if (std::strcmp(argv[a], "--feet-instants") == 0) {
        g_metrics.com_instants = false;
      } else if (std::strcmp(argv[a], "--min-fall-fraction") == 0 && a + 1 < argc) {
        g_metrics.min_fall_fraction = std::stod(argv[++a]);
      } else if (std::strcmp(argv[a], "--com-search-s") == 0 && a + 1 < argc) {
        g_metrics.com_search_time_s = std::stod(argv[++a]);
      } else if (std::strcmp(argv[a], "--min-kink-gain") == 0 && a + 1 < argc) {
        g_metrics.min_kink_gain = std::stod(argv[++a]);
      } else if (std::strcmp(argv[a], "--no-camera-depth") == 0) {
        g_camera_depth = false;
      } else if (std::strcmp(argv[a], "--stance-depth-s") == 0 && a + 1 < argc) {
        g_metrics.stance_depth.window_s = std::stod(argv[++a]);
      } else if (std::strcmp(argv[a], "--stance-s") == 0 && a + 1 < argc) {
        g_metrics.com_flight.stance_time_s = std::stod(argv[++a]);
      } else {
        throw takeoff::InputError(std::string("unknown argument ") + argv[a]);
      }
    }
    if (analysis_dir && !fs::is_directory(*analysis_dir)) {
      throw takeoff::InputError("--analysis-dir " + analysis_dir->string() + " is not a folder");
    }
    std::vector<fs::path> clips;
    for (const auto& entry : fs::directory_iterator(root)) {
      if (entry.is_directory() && fs::exists(entry.path() / takeoff::eval::kTruthFileName)) {
        clips.push_back(entry.path());
      }
    }
    std::sort(clips.begin(), clips.end());
    if (clips.empty()) throw takeoff::InputError("no <clip>/truth.json under " + root.string());

    Errors truth_authored, truth_mocap, tracked_authored, tracked_mocap;
    std::printf("biomechanics from truth poses: |result - truth| per clip (worst jump)\n");
    PrintHeader();
    std::vector<takeoff::io::AnalysisFile> truths;
    for (const fs::path& clip : clips) {
      truths.push_back(
          takeoff::eval::ReadTruthFile((clip / takeoff::eval::kTruthFileName).string()));
      ScoreClip(clip, truths.back(), truths.back(),
                {IsMocap(clip) ? &truth_mocap : &truth_authored});
    }
    PrintMeanMax("authored", truth_authored);
    PrintMeanMax("mocap (not judged)", truth_mocap);

    if (analysis_dir) {
      std::printf("\nbiomechanics from tracked poses (%s/<clip>/analysis.json, biomech run again "
                  "on its frames): |result - truth| per clip (worst jump)\n",
                  analysis_dir->c_str());
      PrintHeader();
      for (size_t i = 0; i < clips.size(); ++i) {
        const fs::path file = *analysis_dir / clips[i].filename() / "analysis.json";
        Errors* sink = IsMocap(clips[i]) ? &tracked_mocap : &tracked_authored;
        if (!fs::exists(file)) {
          std::printf("%-26s no %s\n", clips[i].filename().c_str(), file.c_str());
          CountMissingClip(truths[i], {sink});
          continue;
        }
        ScoreClip(clips[i], truths[i], takeoff::io::ReadAnalysisFile(file.string()), {sink});
      }
      PrintMeanMax("authored", tracked_authored);
      PrintMeanMax("mocap (not judged)", tracked_mocap);
    }
    PrintSummary(truth_authored, analysis_dir ? &tracked_authored : nullptr);
    return 0;
  } catch (const takeoff::Error& e) {
    std::fprintf(stderr, "biomech_accuracy: %s\n", e.what());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "biomech_accuracy: %s\n", e.what());
    return 1;
  }
}
