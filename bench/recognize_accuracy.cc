// Skill recognition accuracy over held-apart clips (never used for training):
// skill accuracy, the confusion matrix, the paper's skill error rate (joint
// angles lost or off by more than a tolerance over the joint angles of the
// truth's jumps), the jump error rate (substitutions, deletions and
// insertions over the truth jumps, as a word error rate), and
// the phase boundary errors in frames, for authored and motion-capture clips
// separately.
//
// Usage: recognize_accuracy [--model MODEL] [--analysis-dir DIR] [--noise-m SIGMA]
//                           [--no-unknown-test] CLIPS
//   CLIPS           folder of clips, each CLIPS/<name>/truth.json (e.g. out/devset)
//   --model         a model file (default: the shipped data/models/recognizer.json)
//   --analysis-dir  poses to recognise from: DIR/<name>/analysis.json or DIR/<name>.json
//                   or CLIPS/<name>/DIR/analysis.json (recognize_make_tracked_set.sh's
//                   `tracked`) (e.g. a tracker's output); default: the truth poses themselves
//   --angle-tolerance-deg  a joint angle off by more than T degrees is a tracking error
//                   in the paper's skill error rate (default 10)
//   --noise-m       adds Gaussian noise of SIGMA metres to every keypoint and COM of
//                   every frame (fixed seed), a stand-in for tracking error
// Every jump's skill is recognised from the poses alone (the truth's skills
// are never read by the pipeline: they are removed from the input).

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/io/names.h"
#include "takeoff/pipeline/pose_analysis.h"
#include "takeoff/recognize/model.h"

namespace {

using namespace takeoff;

struct Boundary {
  std::string name;
  std::vector<double> errors;
};

struct Group {
  int truth_jumps = 0, correct = 0, substitutions = 0, deletions = 0, insertions = 0;
  std::map<std::string, std::map<std::string, int>> confusion;  // truth -> predicted -> count
  std::vector<Boundary> boundaries = {
      {"start", {}}, {"push start", {}}, {"takeoff", {}}, {"landing", {}}, {"end", {}}};
  int phase_frames = 0, phase_agree = 0;
  // The paper's skill error rate: joint angles of the truth's jump frames
  // (start to end) that the poses miss (lost frame, undefined angle) or get
  // wrong by more than the tolerance, over all of them.
  long angles = 0, angle_errors = 0;
  double angle_abs_error_deg = 0.0;  // sum over the angles the poses have
  long angles_measured = 0;
};

double angle_tolerance_deg = 10.0;

// First frame of `phase` in [from, to], or -1.
int64_t FirstOf(const io::AnalysisFile& f, io::Phase phase, int64_t from, int64_t to) {
  for (const io::FrameRecord& r : f.frames) {
    if (r.frame >= from && r.frame <= to && r.phase == phase) return r.frame;
  }
  return -1;
}

void PrintGroup(const std::string& title, const Group& g) {
  std::printf("\n== %s: %d truth jumps ==\n", title.c_str(), g.truth_jumps);
  if (g.truth_jumps == 0) return;
  std::printf("skill accuracy          %.1f %% (%d / %d)\n", 100.0 * g.correct / g.truth_jumps,
              g.correct, g.truth_jumps);
  std::printf("jump error rate (WER)   %.1f %% (S %d + D %d + I %d) / N %d\n",
              100.0 * (g.substitutions + g.deletions + g.insertions) / g.truth_jumps,
              g.substitutions, g.deletions, g.insertions, g.truth_jumps);
  int unknown = 0;
  for (const auto& [truth, row] : g.confusion) {
    const auto it = row.find("unknown");
    if (truth != "unknown" && it != row.end()) unknown += it->second;
  }
  std::printf("wrong jumps             %d: %d flights biomech missed, %d unknown, %d another skill\n",
              g.truth_jumps - g.correct, g.deletions, unknown, g.substitutions - unknown);
  if (g.angles > 0) {
    std::printf(
        "paper's skill error rate %.1f %% (%ld of %ld joint angles of the jump frames lost or "
        "off by > %.0f deg; mean |error| %.1f deg)\n",
        100.0 * g.angle_errors / g.angles, g.angle_errors, g.angles, angle_tolerance_deg,
        g.angles_measured ? g.angle_abs_error_deg / g.angles_measured : 0.0);
  }
  std::printf("phase agreement         %.1f %% of frames\n",
              g.phase_frames ? 100.0 * g.phase_agree / g.phase_frames : 0.0);
  {
    double sum = 0;
    size_t count = 0;
    for (const Boundary& b : g.boundaries) {
      for (double e : b.errors) sum += std::abs(e);
      count += b.errors.size();
    }
    if (count > 0) {
      std::printf("phase boundary error    mean |error| %.2f frames over %zu boundaries (the five "
                  "below)\n",
                  sum / count, count);
    }
  }
  for (const Boundary& b : g.boundaries) {
    if (b.errors.empty()) continue;
    double sum = 0, signed_sum = 0, max = 0;
    std::vector<double> abs_errors;
    for (double e : b.errors) {
      sum += std::abs(e);
      signed_sum += e;
      max = std::max(max, std::abs(e));
      abs_errors.push_back(std::abs(e));
    }
    std::sort(abs_errors.begin(), abs_errors.end());
    std::printf(
        "boundary %-12s   mean |error| %.2f frames, median %.0f, max %.0f, mean %+.2f (%zu "
        "jumps)\n",
        b.name.c_str(), sum / b.errors.size(), abs_errors[abs_errors.size() / 2], max,
        signed_sum / b.errors.size(), b.errors.size());
  }
  std::printf("confusion (rows truth, columns recognised):\n%-20s", "");
  std::vector<std::string> cols;
  for (std::string_view s : io::kSkillNames) cols.emplace_back(s);
  cols.push_back("(missed)");
  for (const std::string& c : cols) std::printf(" %5.5s", c.c_str());
  std::printf("\n");
  for (const auto& [truth, row] : g.confusion) {
    std::printf("%-20s", truth.c_str());
    for (const std::string& c : cols) {
      const auto it = row.find(c);
      std::printf(" %5d", it == row.end() ? 0 : it->second);
    }
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string model_path, analysis_dir, clips;
  bool unknown_test = true;
  double noise_m = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--model" && i + 1 < argc) {
      model_path = argv[++i];
    } else if (a == "--analysis-dir" && i + 1 < argc) {
      analysis_dir = argv[++i];
    } else if (a == "--noise-m" && i + 1 < argc) {
      noise_m = std::stod(argv[++i]);
    } else if (a == "--angle-tolerance-deg" && i + 1 < argc) {
      angle_tolerance_deg = std::stod(argv[++i]);
    } else if (a == "--no-unknown-test") {
      unknown_test = false;
    } else if (clips.empty() && a[0] != '-') {
      clips = a;
    } else {
      std::fprintf(stderr,
                   "usage: recognize_accuracy [--model M] [--analysis-dir D] [--noise-m S] "
                   "[--angle-tolerance-deg T] [--no-unknown-test] CLIPS\n");
      return 2;
    }
  }
  if (clips.empty()) {
    std::fprintf(stderr,
                 "usage: recognize_accuracy [--model M] [--analysis-dir D] [--noise-m S] "
                 "[--no-unknown-test] CLIPS\n");
    return 2;
  }
  try {
    recognize::RecognizerModel loaded;
    pipeline::PoseAnalysisOptions options;
    options.recognizer.unknown_test = unknown_test;
    if (!model_path.empty()) {
      loaded = recognize::ModelFromJson(io::ReadWholeFile(model_path, "model"), model_path);
      options.skill_model = &loaded;
    } else if (!recognize::ShippedModel()) {
      throw InputError("no shipped model; give --model");
    }

    std::vector<std::filesystem::path> dirs;
    for (const auto& e : std::filesystem::directory_iterator(clips)) {
      if (std::filesystem::exists(e.path() / "truth.json")) dirs.push_back(e.path());
    }
    std::sort(dirs.begin(), dirs.end());
    std::map<std::string, Group> groups;
    std::printf("%-28s %-20s %-20s %5s %s\n", "clip", "truth", "recognised", "conf",
                "boundary errors (start push end)");
    for (const std::filesystem::path& dir : dirs) {
      const std::string name = dir.filename().string();
      const io::AnalysisFile truth = io::ReadAnalysisFile((dir / "truth.json").string());
      io::AnalysisFile poses = truth;
      if (!analysis_dir.empty()) {
        std::filesystem::path p = std::filesystem::path(analysis_dir) / name / "analysis.json";
        if (!std::filesystem::exists(p)) p = std::filesystem::path(analysis_dir) / (name + ".json");
        if (!std::filesystem::exists(p)) p = dir / analysis_dir / "analysis.json";
        if (!std::filesystem::exists(p)) {
          std::printf("%-28s (no analysis, skipped)\n", name.c_str());
          continue;
        }
        poses = io::ReadAnalysisFile(p.string());
      }
      if (noise_m > 0.0) {
        uint32_t seed = 2166136261u;  // FNV-1a of the clip name: the same noise on every machine
        for (char c : name) seed = (seed ^ static_cast<unsigned char>(c)) * 16777619u;
        std::mt19937 rng(seed);
        std::normal_distribution<double> noise(0.0, noise_m);
        for (io::FrameRecord& f : poses.frames) {
          if (f.keypoints_3d) {
            for (Eigen::Vector3d& p : *f.keypoints_3d)
              p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
          }
          if (f.com) *f.com += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
          f.joint_angles_deg.clear();
        }
      }
      poses.jumps.clear();  // the recognizer must not see the answer
      for (io::FrameRecord& f : poses.frames) f.phase = io::Phase::kOther;
      const pipeline::PoseAnalysis result = pipeline::AnalyzePoses(poses, options);
      const io::AnalysisFile& out = result.analysis;
      Group& g = groups[name.find("mocap") != std::string::npos ? "motion capture" : "authored"];
      std::vector<bool> used(out.jumps.size(), false);
      for (const io::JumpRecord& tj : truth.jumps) {
        ++g.truth_jumps;
        int best = -1;
        int64_t best_overlap = 0;
        for (size_t k = 0; k < out.jumps.size(); ++k) {
          const int64_t overlap = std::min(tj.landing_frame, out.jumps[k].landing_frame) -
                                  std::max(tj.takeoff_frame, out.jumps[k].takeoff_frame) + 1;
          if (!used[k] && overlap > best_overlap) {
            best_overlap = overlap;
            best = static_cast<int>(k);
          }
        }
        const std::string ts(io::SkillName(tj.skill));
        if (best < 0) {
          ++g.deletions;
          ++g.confusion[ts]["(missed)"];
          std::printf("%-28s %-20s %-20s\n", name.c_str(), ts.c_str(), "(missed)");
          continue;
        }
        used[best] = true;
        const io::JumpRecord& rj = out.jumps[best];
        const std::string rs(io::SkillName(rj.skill));
        ++g.confusion[ts][rs];
        if (rs == ts) {
          ++g.correct;
        } else {
          ++g.substitutions;
        }
        const int64_t t_push =
            FirstOf(truth, io::Phase::kTakeoff, tj.start_frame, tj.takeoff_frame);
        const int64_t r_push = FirstOf(out, io::Phase::kTakeoff, rj.start_frame, rj.takeoff_frame);
        const double e_start = static_cast<double>(rj.start_frame - tj.start_frame);
        const double e_end = static_cast<double>(rj.end_frame - tj.end_frame);
        g.boundaries[0].errors.push_back(e_start);
        if (t_push >= 0 && r_push >= 0)
          g.boundaries[1].errors.push_back(static_cast<double>(r_push - t_push));
        g.boundaries[2].errors.push_back(static_cast<double>(rj.takeoff_frame - tj.takeoff_frame));
        g.boundaries[3].errors.push_back(static_cast<double>(rj.landing_frame - tj.landing_frame));
        g.boundaries[4].errors.push_back(e_end);
        std::printf("%-28s %-20s %-20s %5.2f %+4.0f %+4.0f %+4.0f\n", name.c_str(), ts.c_str(),
                    rs.c_str(), rj.skill_confidence, e_start,
                    t_push >= 0 && r_push >= 0 ? double(r_push - t_push) : NAN, e_end);
      }
      for (size_t k = 0; k < out.jumps.size(); ++k) {
        if (!used[k]) {
          ++g.insertions;
          std::printf("%-28s %-20s %-20s %5.2f (inserted)\n", name.c_str(), "-",
                      std::string(io::SkillName(out.jumps[k].skill)).c_str(),
                      out.jumps[k].skill_confidence);
        }
      }
      // Joint angles of the truth's jump frames against the poses'.
      {
        std::map<int64_t, const io::FrameRecord*> out_frame;
        for (const io::FrameRecord& f : out.frames) out_frame[f.frame] = &f;
        for (const io::FrameRecord& f : truth.frames) {
          bool in_jump = false;
          for (const io::JumpRecord& tj : truth.jumps) {
            in_jump = in_jump || (f.frame >= tj.start_frame && f.frame <= tj.end_frame);
          }
          if (!in_jump) continue;
          const auto it = out_frame.find(f.frame);
          for (const auto& [angle, value] : f.joint_angles_deg) {
            ++g.angles;
            const io::FrameRecord* o = it == out_frame.end() ? nullptr : it->second;
            const auto v = o ? o->joint_angles_deg.find(angle) : f.joint_angles_deg.end();
            if (!o || v == o->joint_angles_deg.end() || !std::isfinite(v->second)) {
              ++g.angle_errors;
              continue;
            }
            const double e = std::abs(v->second - value);
            ++g.angles_measured;
            g.angle_abs_error_deg += e;
            if (e > angle_tolerance_deg) ++g.angle_errors;
          }
        }
      }
      // Per-frame phase agreement over the frames both files have.
      std::map<int64_t, io::Phase> truth_phase;
      for (const io::FrameRecord& f : truth.frames) truth_phase[f.frame] = f.phase;
      for (const io::FrameRecord& f : out.frames) {
        const auto it = truth_phase.find(f.frame);
        if (it == truth_phase.end()) continue;
        ++g.phase_frames;
        g.phase_agree += it->second == f.phase ? 1 : 0;
      }
    }
    for (const auto& [title, g] : groups) PrintGroup(title, g);
  } catch (const Error& e) {
    std::fprintf(stderr, "recognize_accuracy: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  return 0;
}
