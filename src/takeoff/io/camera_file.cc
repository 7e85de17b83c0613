#include "takeoff/io/camera_file.h"

#include "takeoff/core/error.h"
#include "takeoff/io/atomic_file.h"
#include "takeoff/io/camera_json.h"

namespace takeoff::io {
namespace internal {

CameraFile CameraFromJson(const JsonCursor& cursor) {
  cursor.ExpectObject();
  CameraFile camera;
  camera.image_width = static_cast<int>(cursor.Field("image_width").Integer(1, kMaxImageSide));
  camera.image_height = static_cast<int>(cursor.Field("image_height").Integer(1, kMaxImageSide));
  // A focal length beyond 1e6 px is a field of view below a thousandth of a degree.
  constexpr double kMaxFocalPx = 1e6;
  camera.fx = cursor.Field("fx").PositiveNumber(kMaxFocalPx);
  camera.fy = cursor.Field("fy").PositiveNumber(kMaxFocalPx);
  // The principal point lies in the image (a little slack for cropped calibrations).
  camera.cx = cursor.Field("cx").NumberIn(-0.5 * camera.image_width, 1.5 * camera.image_width);
  camera.cy = cursor.Field("cy").NumberIn(-0.5 * camera.image_height, 1.5 * camera.image_height);
  if (const auto distortion = cursor.OptionalField("distortion")) {
    distortion->ExpectArraySize(5, "numbers (k1, k2, p1, p2, k3)");
    std::array<double, 5> k{};
    for (size_t i = 0; i < 5; ++i) k[i] = distortion->Element(i).NumberIn(-1000.0, 1000.0);
    camera.distortion = k;
  }
  if (const auto pose = cursor.OptionalField("pose")) {
    pose->ExpectObject();
    CameraPose p;
    p.height_m = pose->Field("height_m").PositiveNumber(1000.0);
    p.pitch_deg = pose->Field("pitch_deg").NumberIn(-90.0, 90.0);
    p.roll_deg = pose->Field("roll_deg").NumberIn(-180.0, 180.0);
    camera.pose = p;
  }
  return camera;
}

Json CameraToJson(const CameraFile& camera) {
  Json j = Json::object();
  j["image_width"] = camera.image_width;
  j["image_height"] = camera.image_height;
  j["fx"] = camera.fx;
  j["fy"] = camera.fy;
  j["cx"] = camera.cx;
  j["cy"] = camera.cy;
  if (camera.distortion) j["distortion"] = *camera.distortion;
  if (camera.pose) {
    j["pose"] = Json{{"height_m", camera.pose->height_m},
                     {"pitch_deg", camera.pose->pitch_deg},
                     {"roll_deg", camera.pose->roll_deg}};
  }
  return j;
}

}  // namespace internal

CameraFile ParseCameraJson(std::string_view text, const std::string& label) {
  const internal::Json root = internal::ParseJsonText(text, label);
  return internal::CameraFromJson(internal::JsonCursor(root, label));
}

CameraFile ReadCameraFile(const std::string& path) {
  return ParseCameraJson(ReadWholeFile(path, "camera file"), path);
}

std::string CameraToJsonText(const CameraFile& camera) {
  const internal::Json j = internal::CameraToJson(camera);
  const std::string label = "camera to write";
  try {
    internal::CameraFromJson(internal::JsonCursor(j, label));
  } catch (const InputError& e) {
    throw LogicError(std::string("refusing to write an invalid camera: ") + e.what());
  }
  return j.dump(2) + "\n";
}

void WriteCameraFile(const std::string& path, const CameraFile& camera) {
  WriteFileAtomically(path, CameraToJsonText(camera));
}

}  // namespace takeoff::io
