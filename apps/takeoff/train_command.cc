// `takeoff train`: trains the skill recognizer (docs/recognition.md) from
// every */truth.json below a folder and writes the model file atomically.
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
  return Subcommand{app, [flags, &global] { return RunTrain(*flags, global); }};
}

}  // namespace takeoff::app
