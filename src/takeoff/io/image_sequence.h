#pragma once

// Internal to io: image sequences as VideoSources (see video_source.h).

#include <memory>
#include <string>
#include <vector>

#include "takeoff/io/video_source.h"

namespace takeoff::io::internal {

// Files of a printf pattern ("frames/%04d.png"), in frame order. Throws
// InputError when none match or when the numbering has a gap, naming the
// first missing file.
std::vector<std::string> ListImageSequence(const std::string& pattern);

// Image files of a folder, sorted numerically when all names share one
// numbered shape ("frame_0001.png", ...; a gap is an InputError), else by name.
std::vector<std::string> ListImageFolder(const std::string& folder);

// Opens a pattern or a folder as a source at `fps`.
std::unique_ptr<VideoSource> OpenImageSequence(const std::string& pattern, double fps);
std::unique_ptr<VideoSource> OpenImageFolder(const std::string& folder, double fps);

}  // namespace takeoff::io::internal
