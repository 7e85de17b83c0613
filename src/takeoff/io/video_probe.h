#pragma once

// A full check of a video for `takeoff info`: opens it and decodes every
// frame, so the counts are the decodable frames, not the header's claim.

#include <cstdint>
#include <functional>
#include <string>

#include "takeoff/io/video_source.h"

namespace takeoff::io {

// What ProbeVideo found.
struct VideoProbe {
  VideoProperties properties;   // as the header says
  int64_t frames_decoded = 0;   // frames actually decoded
  double duration_s = 0.0;      // frames_decoded / fps
  bool readable = false;        // every frame the header promises decoded
  StreamStatus status = StreamStatus::kEnded;
  std::string status_message;   // "complete", "truncated after frame 41 (the header promises 90)"
};

// Called after each decoded frame with the number decoded so far and the
// header's frame count (0 when unknown).
using ProbeProgress = std::function<void(int64_t frames_decoded, int64_t frames_expected)>;

// Opens `spec` (see OpenVideo) and decodes it to the end. Throws InputError
// when it cannot be opened at all. A camera is not read to its end: its probe
// stops after the first frame.
VideoProbe ProbeVideo(const std::string& spec, const ProbeProgress& progress = {},
                      const VideoSourceOptions& options = {});

}  // namespace takeoff::io
