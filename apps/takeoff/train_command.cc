// `takeoff train`: trains the skill recognizer (docs/recognition.md) from
// every */truth.json below a folder (and, with --poses, the tracker's poses of
// those clips under the truth's labels) and writes the model file atomically.
// Supervised and deterministic: the same files give the same bytes.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/pipeline/recognition.h"
#include "takeoff/recognize/model.h"
#include "takeoff/recognize/train.h"

namespace takeoff::app {
namespace {

struct TrainFlags {
  std::string clips;  // folder searched for truth.json files
  std::string out;    // model file to write
  std::string poses;  // also train on <clip>/<poses>/analysis.json with the truth's labels
  bool phantom_flights_unknown = false;  // tracked flights matching no truth jump are `unknown`
};

// Every truth.json below `dir`, sorted by path (so the order never depends on the file system).
std::vector<std::filesystem::path> TruthFiles(const std::string& dir) {
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) {
    throw InputError("--clips: '" + dir + "' is not a folder");
  }
  std::vector<std::filesystem::path> files;
  for (auto it = std::filesystem::recursive_directory_iterator(
           dir, std::filesystem::directory_options::follow_directory_symlink, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
    if (it->is_regular_file() && it->path().filename() == "truth.json") files.push_back(it->path());
  }
  if (error) throw InputError("--clips: cannot list '" + dir + "': " + error.message());
  std::sort(files.begin(), files.end());
  return files;
}

int RunTrain(const TrainFlags& flags, const GlobalFlags& global) {
  const std::vector<std::filesystem::path> files = TruthFiles(flags.clips);
  if (files.empty()) throw InputError("--clips: no */truth.json below '" + flags.clips + "'");
  std::vector<recognize::LabelledSequence> sequences;
  sequences.reserve(files.size());
  for (const std::filesystem::path& file : files) {
    const io::AnalysisFile truth = io::ReadAnalysisFile(file.string());
    const std::string name = std::filesystem::relative(file.parent_path(), flags.clips).string();
    sequences.push_back(pipeline::LabelledSequenceFromFile(truth, name));
    if (flags.poses.empty()) continue;
    const std::filesystem::path tracked = file.parent_path() / flags.poses / "analysis.json";
    if (!std::filesystem::exists(tracked)) continue;
    sequences.push_back(pipeline::LabelledSequenceFromTrackedFile(
        io::ReadAnalysisFile(tracked.string()), truth, name, flags.phantom_flights_unknown));
  }
  recognize::TrainingSummary summary;
  const recognize::RecognizerModel model =
      recognize::TrainRecognizer(sequences, recognize::TrainingOptions{}, &summary);
  io::WriteFileAtomically(flags.out, recognize::ModelToJson(model));
  if (!global.quiet) {
    std::fprintf(stderr, "takeoff train: %s; wrote %s\n", summary.message.c_str(),
                 flags.out.c_str());
  }
  return 0;
}

}  // namespace

Subcommand AddTrainCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<TrainFlags>();
  CLI::App* app = parent.add_subcommand(
      "train", "Train the skill recognizer from labelled clips (every */truth.json below --clips)");
  app->add_option("--clips", flags->clips, "Folder searched (recursively) for truth.json files")
      ->required();
  app->add_option("--out", flags->out, "Model file to write (JSON, atomically)")->required();
  app->add_option("--poses", flags->poses,
                  "Also train on each clip's tracked poses, CLIP/POSES/analysis.json (from "
                  "takeoff analyze), with the labels of CLIP/truth.json");
  app->add_flag("--phantom-flights-unknown", flags->phantom_flights_unknown,
                "With --poses: flights found in the tracked poses that match no truth jump "
                "train the unknown class");
  return Subcommand{app, [flags, &global] { return RunTrain(*flags, global); }};
}

}  // namespace takeoff::app
