// `takeoff biomech`: the biomechanics of a pose file alone. Reads any
// analysis.json-layout file whose frames carry 3D poses (a synthetic clip's
// truth.json, a tracker's analysis.json), finds the jumps and writes a full
// "takeoff-analysis" file (phases, joint angles, jump metrics, what-if) to
// --out, atomically. Definitions: docs/biomechanics.md.

#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/io/analysis_file.h"
#include "takeoff/pipeline/pose_analysis.h"

namespace takeoff::app {
namespace {

struct BiomechFlags {
  std::string poses;  // input pose file
  std::string out;    // analysis.json to write
  double fps = 0.0;   // 0: the file's video.fps
  bool no_tradeoff = false;
};

int RunBiomech(const BiomechFlags& flags, const GlobalFlags& global) {
  pipeline::PoseAnalysisOptions options;
  if (flags.fps != 0.0) options.fps = flags.fps;
  options.tradeoff_rows = !flags.no_tradeoff;
  options.Check();

  const io::AnalysisFile poses = io::ReadAnalysisFile(flags.poses);
  const pipeline::PoseAnalysis result = pipeline::AnalyzePoses(poses, options);
  if (!result.summary.success) {
    throw InputError(flags.poses + ": " + result.summary.message +
                     " (no frame is tracked with keypoints_3d and com)");
  }
  io::WriteAnalysisFile(flags.out, result.analysis);
  if (!global.quiet) {
    std::fprintf(stderr, "takeoff biomech: %s; wrote %s\n", result.summary.message.c_str(),
                 flags.out.c_str());
  }
  return 0;
}

}  // namespace

Subcommand AddBiomechCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<BiomechFlags>();
  CLI::App* app = parent.add_subcommand(
      "biomech",
      "Biomechanics from a pose file (truth.json or analysis.json): phases, jumps, what-if");
  app->add_option("--poses", flags->poses, "File whose frames carry keypoints_3d and com")
      ->required();
  app->add_option("--out", flags->out, "analysis.json to write (atomically)")->required();
  app->add_option("--fps", flags->fps, "Frame rate of the poses (default: the file's video.fps)")
      ->check(CLI::PositiveNumber);
  app->add_flag("--no-tradeoff", flags->no_tradeoff,
                "Leave out the speed-angle trade-off rows (what_if_tradeoff)");
  return Subcommand{app, [flags, &global] { return RunBiomech(*flags, global); }};
}

}  // namespace takeoff::app
