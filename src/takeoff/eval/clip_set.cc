#include "takeoff/eval/clip_set.h"

#include <algorithm>
#include <filesystem>
#include <system_error>
#include <utility>
#include <vector>

#include "takeoff/core/error.h"

namespace takeoff::eval {
namespace {

namespace fs = std::filesystem;

void RequireDirectory(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError("cannot read " + what + " '" + path + "': no such folder");
  if (!fs::is_directory(path, ec)) {
    throw InputError("cannot read " + what + " '" + path + "': not a folder");
  }
}

}  // namespace

io::AnalysisFile ReadTruthFile(const std::string& path) {
  io::AnalysisFile truth = io::ReadAnalysisFile(path);
  if (truth.format != io::AnalysisFormat::kTruth) {
    throw InputError(path + ": .format must be \"takeoff-truth\" for a truth file, got \"" +
                     std::string(io::AnalysisFormatName(truth.format)) + "\"");
  }
  return truth;
}

EvalReport EvaluateFiles(const std::string& truth_path, const std::string& result_path,
                         const EvalOptions& options) {
  options.Check();
  const io::AnalysisFile truth = ReadTruthFile(truth_path);
  const io::AnalysisFile result = io::ReadAnalysisFile(result_path);
  std::vector<ClipEval> clips;
  clips.push_back(EvaluateClip(truth, result, options, result_path));
  return Aggregate(std::move(clips));
}

EvalReport EvaluateDirectories(const std::string& truth_dir, const std::string& result_dir,
                               const EvalOptions& options) {
  options.Check();
  RequireDirectory(truth_dir, "truth folder");
  RequireDirectory(result_dir, "result folder");
  std::vector<std::string> names;
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(truth_dir, ec)) {
    if (entry.is_directory(ec) && fs::is_regular_file(entry.path() / kTruthFileName, ec)) {
      names.push_back(entry.path().filename().string());
    }
  }
  if (ec) throw InputError("cannot list truth folder '" + truth_dir + "': " + ec.message());
  if (names.empty()) {
    throw InputError("truth folder '" + truth_dir + "' holds no <clip>/" + kTruthFileName);
  }
  std::sort(names.begin(), names.end());

  std::vector<ClipEval> clips;
  for (const std::string& name : names) {
    const io::AnalysisFile truth = ReadTruthFile((fs::path(truth_dir) / name / kTruthFileName).string());
    const fs::path result_path = fs::path(result_dir) / name / kResultFileName;
    if (fs::exists(result_path, ec)) {
      clips.push_back(EvaluateClip(truth, io::ReadAnalysisFile(result_path.string()), options, name));
    } else {
      ClipEval clip = EvaluateClip(truth, io::AnalysisFile{}, options, name);
      clip.result_present = false;
      clips.push_back(std::move(clip));
    }
  }
  return Aggregate(std::move(clips));
}

}  // namespace takeoff::eval
