#pragma once

// Internal to io: camera.json as a JSON value, shared by camera.json and the
// "camera" member of analysis.json.

#include "takeoff/io/camera_file.h"
#include "takeoff/io/json_cursor.h"

namespace takeoff::io::internal {

// Validates and converts a camera object.
CameraFile CameraFromJson(const JsonCursor& cursor);

// Converts to a JSON object with the formats.md field names.
Json CameraToJson(const CameraFile& camera);

}  // namespace takeoff::io::internal
