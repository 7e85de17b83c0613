// `takeoff synth`: renders a synthetic clip with exact ground truth.

#include <cstdio>
#include <optional>
#include <string>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/io/names.h"
#include "takeoff/synth/clip.h"

namespace takeoff::app {
namespace {

struct SynthFlags {
  std::string skill;
  uint32_t seed = 1;
  std::string out;
  std::string size = "320x240";
  double fps = 30.0;
  double athlete_height = 0.0;
  std::string sex;
  std::string view = "side";
  int blur_samples = 3;
  bool no_masks = false;
  bool truth_only = false;
  std::string bvh;
  int from = 1;
  int to = -1;
};

// Parses WIDTHxHEIGHT.
void ParseSize(const std::string& text, int* width, int* height) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) {
    throw UsageError("--size: expected WIDTHxHEIGHT such as 320x240, got '" + text + "'");
  }
  *width = w;
  *height = h;
}

int RunSynth(const SynthFlags& flags, const GlobalFlags& global) {
  synth::ClipOptions options;
  if (flags.skill.empty() && flags.bvh.empty()) {
    throw UsageError("--skill is required (or --bvh FILE for real motion)");
  }
  const auto skill = flags.skill.empty() ? std::optional<io::Skill>(io::Skill::kUnknown)
                                         : io::ParseSkill(flags.skill);
  if (!skill || (*skill == io::Skill::kUnknown && flags.bvh.empty())) {
    throw UsageError("--skill: unknown skill '" + flags.skill +
                     "' (one of straight_jump, tuck_jump, pike_jump, straddle_jump, split_leap, "
                     "standing_long_jump, back_tuck_salto, flic_flac, twisting_salto)");
  }
  options.skill = *skill;
  options.seed = flags.seed;
  ParseSize(flags.size, &options.width, &options.height);
  options.fps = flags.fps;
  if (flags.athlete_height != 0.0) options.athlete_height_m = flags.athlete_height;
  if (!flags.sex.empty()) {
    const auto sex = io::ParseSex(flags.sex);
    if (!sex) throw UsageError("--sex: expected female or male, got '" + flags.sex + "'");
    options.sex = *sex;
  }
  const auto view = synth::ParseView(flags.view);
  if (!view) throw UsageError("--view: expected side, oblique or front, got '" + flags.view + "'");
  options.view = *view;
  options.blur_samples = flags.blur_samples;
  options.write_masks = !flags.no_masks && !flags.truth_only;
  options.truth_only = flags.truth_only;
  if (!flags.bvh.empty() && flags.athlete_height != 0.0) {
    throw UsageError("--athlete-height cannot be combined with --bvh (the actor's own stature is used)");
  }
  options.bvh_path = flags.bvh;
  options.bvh_from = flags.from;
  options.bvh_to = flags.to;
  const synth::ClipSummary summary = synth::WriteClip(options, flags.out);
  if (!global.quiet) {
    std::fprintf(stderr, "%s (%.1f s of video, rendered at %.0f fps)\n", summary.message.c_str(),
                 summary.duration_s, summary.frames / std::max(summary.render_seconds, 1e-9));
  }
  return 0;
}

}  // namespace

Subcommand AddSynthCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<SynthFlags>();
  CLI::App* app = parent.add_subcommand(
      "synth", "Render a synthetic clip with exact ground truth (clip.mp4, camera.json, truth.json, masks/)");
  app->add_option("--skill", flags->skill,
                  "Skill to perform (formats.md vocabulary); with --bvh, the label of the take");
  app->add_option("--seed", flags->seed, "Random seed: the same seed gives the same clip");
  app->add_option("--out", flags->out, "Output folder")->required();
  app->add_option("--size", flags->size, "Image size WIDTHxHEIGHT (default 320x240)");
  app->add_option("--fps", flags->fps, "Frame rate (default 30)");
  app->add_option("--athlete-height", flags->athlete_height,
                  "Stature in metres (default: drawn from the seed, 1.20-1.95)")
      ->check(CLI::PositiveNumber);
  app->add_option("--sex", flags->sex, "female or male (default: drawn from the seed)");
  app->add_option("--view", flags->view, "side, oblique or front (default side)");
  app->add_option("--blur-samples", flags->blur_samples, "Sub-frames per frame for motion blur (default 3)");
  app->add_flag("--no-masks", flags->no_masks, "Do not write masks/");
  app->add_flag("--truth-only", flags->truth_only,
                "Write only truth.json and camera.json (no video, no masks): for training sets");
  app->add_option("--bvh", flags->bvh, "Drive the athlete with real motion capture (BVH, CMU joint names)");
  app->add_option("--from", flags->from, "First BVH frame (default 1: CMU frame 0 is a T-pose)")
      ->check(CLI::NonNegativeNumber);
  app->add_option("--to", flags->to, "Last BVH frame, inclusive (default: the last)");
  return {app, [flags, &global] { return RunSynth(*flags, global); }};
}

}  // namespace takeoff::app
