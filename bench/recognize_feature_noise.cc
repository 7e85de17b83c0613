// How well the tracker measures each recognizer feature: over the truth's
// flight frames of every clip with a tracked analysis, the tracked-minus-truth
// error of each feature (bias and RMS) next to its signal, the spread of the
// per-skill means of the truth's flight features, all in the model's
// standardised units. A feature whose error is as large as its signal cannot
// tell skills apart from tracked poses.
//
// Usage: recognize_feature_noise [--model MODEL] --analysis-dir DIR CLIPS
//   CLIPS           folder of clips, each CLIPS/<name>/truth.json (e.g. out/devset)
//   --analysis-dir  DIR/<name>/analysis.json or DIR/<name>.json, or
//                   CLIPS/<name>/<DIR>/analysis.json when DIR is relative and not a folder

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/io/names.h"
#include "takeoff/pipeline/pose_analysis.h"
#include "takeoff/recognize/features.h"
#include "takeoff/recognize/model.h"

using namespace takeoff;

int main(int argc, char** argv) {
  std::string model_path, analysis_dir, clips;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--model" && i + 1 < argc) {
      model_path = argv[++i];
    } else if (a == "--analysis-dir" && i + 1 < argc) {
      analysis_dir = argv[++i];
    } else if (clips.empty() && !a.empty() && a[0] != '-') {
      clips = a;
    } else {
      clips.clear();
      break;
    }
  }
  if (clips.empty() || analysis_dir.empty()) {
    std::fprintf(stderr, "usage: recognize_feature_noise [--model M] --analysis-dir D CLIPS\n");
    return 2;
  }
  try {
    recognize::RecognizerModel loaded;
    const recognize::RecognizerModel* model = nullptr;
    if (!model_path.empty()) {
      loaded = recognize::ModelFromJson(io::ReadWholeFile(model_path, "model"), model_path);
      model = &loaded;
    } else {
      model = recognize::ShippedModel();
    }
    if (!model) throw InputError("no shipped model; give --model");
    const int nf = recognize::kNumFeatures;
    std::vector<double> sum(nf, 0.0), sq(nf, 0.0);
    long count = 0;
    // skill -> per-feature sum of truth flight features, and frame count
    std::map<std::string, std::pair<std::vector<double>, long>> per_skill;
    std::vector<std::filesystem::path> dirs;
    for (const auto& e : std::filesystem::directory_iterator(clips)) {
      if (std::filesystem::exists(e.path() / "truth.json")) dirs.push_back(e.path());
    }
    std::sort(dirs.begin(), dirs.end());
    int used = 0;
    for (const std::filesystem::path& dir : dirs) {
      const std::string name = dir.filename().string();
      std::filesystem::path p = std::filesystem::path(analysis_dir) / name / "analysis.json";
      if (!std::filesystem::exists(p)) p = std::filesystem::path(analysis_dir) / (name + ".json");
      if (!std::filesystem::exists(p)) p = dir / analysis_dir / "analysis.json";
      if (!std::filesystem::exists(p)) continue;
      const io::AnalysisFile truth = io::ReadAnalysisFile((dir / "truth.json").string());
      const io::AnalysisFile tracked = io::ReadAnalysisFile(p.string());
      const double fps = truth.video.fps;
      const recognize::FeatureSeries ft = recognize::ComputeFeatures(
          pipeline::BodySeriesFromAnalysisFile(truth, fps), model->features);
      const recognize::FeatureSeries fr = recognize::ComputeFeatures(
          pipeline::BodySeriesFromAnalysisFile(tracked, fps), model->features);
      ++used;
      for (const io::JumpRecord& j : truth.jumps) {
        auto& [skill_sum, skill_n] = per_skill[std::string(io::SkillName(j.skill))];
        skill_sum.resize(nf, 0.0);
        for (int64_t f = j.takeoff_frame + 1; f < j.landing_frame; ++f) {
          if (f < 0 || f >= ft.size() || !ft.valid[f]) continue;
          const Eigen::VectorXd t = model->Standardise(ft.values.col(f));
          for (int k = 0; k < nf; ++k) skill_sum[k] += t(k);
          ++skill_n;
          if (f >= fr.size() || !fr.valid[f]) continue;
          const Eigen::VectorXd r = model->Standardise(fr.values.col(f));
          for (int k = 0; k < nf; ++k) {
            sum[k] += r(k) - t(k);
            sq[k] += (r(k) - t(k)) * (r(k) - t(k));
          }
          ++count;
        }
      }
    }
    std::printf("%d clips, %ld tracked flight frames, %zu skills\n", used, count, per_skill.size());
    std::printf("%-24s %8s %8s %8s %8s\n", "feature", "bias", "rms", "signal", "snr");
    for (int k = 0; k < nf; ++k) {
      double m = 0, m2 = 0;
      for (const auto& [skill, s] : per_skill) {
        const double mean = s.second ? s.first[k] / s.second : 0.0;
        m += mean;
        m2 += mean * mean;
      }
      const double ns = static_cast<double>(per_skill.size());
      const double signal = ns > 0 ? std::sqrt(std::max(0.0, m2 / ns - (m / ns) * (m / ns))) : 0;
      const double bias = count ? sum[k] / count : 0.0;
      const double rms = count ? std::sqrt(sq[k] / count) : 0.0;
      std::printf("%-24s %8.2f %8.2f %8.2f %8.2f\n",
                  std::string(recognize::kFeatureNames[k]).c_str(), bias, rms, signal,
                  rms > 0 ? signal / rms : 0.0);
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "recognize_feature_noise: %s\n", e.what());
    return static_cast<int>(e.code());
  }
  return 0;
}
