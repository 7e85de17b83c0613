// `takeoff eval`: compares an analysis with the exact ground truth of a
// synthetic clip (or two folders of clips) and prints the errors as a table;
// --json also writes them as a JSON report. Measures: docs/eval.md.

#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/eval/clip_set.h"
#include "takeoff/eval/report.h"

namespace takeoff::app {
namespace {

struct EvalFlags {
  std::string truth;       // one truth file
  std::string result;      // its analysis
  std::string truth_dir;   // D/<clip>/truth.json
  std::string result_dir;  // R/<clip>/analysis.json
  std::string json;        // report file, optional
  double pck_fraction = 0.05;
};

int RunEval(const EvalFlags& flags) {
  const bool files = !flags.truth.empty() || !flags.result.empty();
  const bool dirs = !flags.truth_dir.empty() || !flags.result_dir.empty();
  if (files && dirs) {
    throw UsageError("give either --truth/--result or --truth-dir/--result-dir, not both");
  }
  if (!files && !dirs) {
    throw UsageError("give --truth FILE --result FILE, or --truth-dir D --result-dir R");
  }
  if (files && (flags.truth.empty() || flags.result.empty())) {
    throw UsageError("--truth and --result go together");
  }
  if (dirs && (flags.truth_dir.empty() || flags.result_dir.empty())) {
    throw UsageError("--truth-dir and --result-dir go together");
  }
  eval::EvalOptions options;
  options.pck_fraction = flags.pck_fraction;
  options.Check();

  const eval::EvalReport report =
      files ? eval::EvaluateFiles(flags.truth, flags.result, options)
            : eval::EvaluateDirectories(flags.truth_dir, flags.result_dir, options);
  std::fputs(eval::FormatReportTable(report).c_str(), stdout);
  std::fflush(stdout);
  if (!flags.json.empty()) eval::WriteReportJson(flags.json, report);
  return 0;
}

}  // namespace

Subcommand AddEvalCommand(CLI::App& parent, const GlobalFlags& /*global*/) {
  auto flags = std::make_shared<EvalFlags>();
  CLI::App* app = parent.add_subcommand(
      "eval", "Compare analysis.json with the ground truth of a synthetic clip (or folders of clips)");
  app->add_option("--truth", flags->truth, "Ground truth file (\"format\": \"takeoff-truth\")");
  app->add_option("--result", flags->result, "analysis.json to evaluate");
  app->add_option("--truth-dir", flags->truth_dir, "Folder of clips: <clip>/truth.json");
  app->add_option("--result-dir", flags->result_dir,
                  "Folder of results: <clip>/analysis.json (a missing one counts as all misses)");
  app->add_option("--json", flags->json, "Also write the report as JSON to this file");
  app->add_option("--pck-fraction", flags->pck_fraction,
                  "PCK radius as a fraction of the athlete's image height")
      ->check(CLI::Range(1e-6, 1.0));
  return Subcommand{app, [flags] { return RunEval(*flags); }};
}

}  // namespace takeoff::app
