// `takeoff info VIDEO`: decodes a video (file, image sequence or folder) to
// the end and prints what it holds and whether every frame is readable.

#include <cstdio>
#include <memory>
#include <string>

#include "commands.h"
#include "takeoff/core/error.h"
#include "takeoff/core/progress.h"
#include "takeoff/io/video_probe.h"

namespace takeoff::app {
namespace {

struct InfoFlags {
  std::string video;
  double fps = 30.0;  // for image sequences
};

int RunInfo(const InfoFlags& flags, const GlobalFlags& global) {
  io::VideoSourceOptions options;
  options.image_sequence_fps = flags.fps;
  std::unique_ptr<ProgressBar> bar;
  const io::VideoProbe probe = io::ProbeVideo(
      flags.video,
      [&](int64_t done, int64_t expected) {
        if (!bar) bar = std::make_unique<ProgressBar>("probing", expected, !global.quiet);
        bar->Update(done);
      },
      options);
  if (bar) bar->Finish();
  const io::VideoProperties& p = probe.properties;
  std::printf("video:    %s\n", flags.video.c_str());
  std::printf("kind:     %s\n", p.kind.c_str());
  std::printf("frames:   %lld", static_cast<long long>(probe.frames_decoded));
  if (p.frame_count > 0 && p.frame_count != probe.frames_decoded) {
    std::printf(" (header says %lld)", static_cast<long long>(p.frame_count));
  }
  std::printf("\nfps:      %.3f\n", p.fps);
  std::printf("size:     %dx%d\n", p.width, p.height);
  std::printf("duration: %.3f s\n", probe.duration_s);
  std::printf("codec:    %s\n", p.codec.c_str());
  std::printf("readable: %s\n", probe.readable ? "yes" : ("no, " + probe.status_message).c_str());
  std::fflush(stdout);
  if (!probe.readable) {
    throw InputError("video '" + flags.video + "' is " + probe.status_message);
  }
  return 0;
}

}  // namespace

Subcommand AddInfoCommand(CLI::App& parent, const GlobalFlags& global) {
  auto flags = std::make_shared<InfoFlags>();
  CLI::App* app = parent.add_subcommand(
      "info", "Decode a video to the end and print its frames, fps, size, duration and codec");
  app->add_option("video", flags->video,
                  "Video file, image pattern (frames/%04d.png) or folder of images")
      ->required();
  app->add_option("--fps", flags->fps, "Frame rate of an image sequence")
      ->check(CLI::Range(0.001, 10000.0));
  return Subcommand{app, [flags, &global] { return RunInfo(*flags, global); }};
}

}  // namespace takeoff::app
