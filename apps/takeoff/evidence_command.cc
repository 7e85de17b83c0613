// `takeoff evidence`: writes what the tracker sees of a video (silhouettes,
// a side-by-side preview and per-frame status).

#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "takeoff/vision/export.h"

namespace takeoff::app {
namespace {

struct EvidenceFlags {
  std::string video;
  std::string out;
  std::string background;
  bool no_preview = false;
};

int RunEvidence(const EvidenceFlags& flags, const GlobalFlags& global) {
  vision::ExportOptions options;
  options.background_path = flags.background;
  options.write_preview = !flags.no_preview;
  options.progress = !global.quiet;
  const vision::ExportSummary summary = vision::ExportEvidence(flags.video, flags.out, options);
  if (!global.quiet) std::fprintf(stderr, "%s\n", summary.message.c_str());
  return 0;
}

}  // namespace

Subcommand AddEvidenceCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<EvidenceFlags>();
  CLI::App* app = parent.add_subcommand(
      "evidence",
      "Write the athlete's silhouette of every frame (DIR/masks/NNNN.png), a side-by-side "
      "preview (DIR/preview.mp4) and per-frame status (DIR/status.csv)");
  app->add_option("video", flags->video, "Video file, image sequence or camera")->required();
  app->add_option("--out", flags->out, "Output folder")->required();
  app->add_option("--background", flags->background,
                  "Image of the empty scene (default: learned from the video)");
  app->add_flag("--no-preview", flags->no_preview, "Do not write preview.mp4");
  return {app, [flags, &global] { return RunEvidence(*flags, global); }};
}

}  // namespace takeoff::app
