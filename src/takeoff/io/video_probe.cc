#include "takeoff/io/video_probe.h"

#include <opencv2/core.hpp>

namespace takeoff::io {

VideoProbe ProbeVideo(const std::string& spec, const ProbeProgress& progress,
                      const VideoSourceOptions& options) {
  const std::unique_ptr<VideoSource> source = OpenVideo(spec, options);
  VideoProbe probe;
  probe.properties = source->properties();
  const bool camera = probe.properties.kind == "camera";
  cv::Mat image;
  while (source->Read(&image, nullptr)) {
    if (progress) progress(source->frames_read(), probe.properties.frame_count);
    if (camera) break;
  }
  probe.frames_decoded = source->frames_read();
  probe.duration_s = static_cast<double>(probe.frames_decoded) / probe.properties.fps;
  probe.status = camera ? StreamStatus::kReading : source->status();
  probe.readable = camera || probe.status == StreamStatus::kEnded;
  probe.status_message = camera ? "live" : source->StatusMessage();
  return probe;
}

}  // namespace takeoff::io
