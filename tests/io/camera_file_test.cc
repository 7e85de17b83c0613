#include "takeoff/io/camera_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/testing/temp_dir.h"
#include "takeoff/core/error.h"

namespace takeoff::io {
namespace {

constexpr const char* kExample = R"({
  "image_width": 320, "image_height": 240,
  "fx": 277.1, "fy": 277.1, "cx": 160.0, "cy": 120.0,
  "distortion": [0, 0, 0, 0, 0],
  "pose": { "height_m": 1.10, "pitch_deg": -4.0, "roll_deg": 0.0 }
})";

// The message of the InputError that parsing `text` throws, or "" if none.
std::string ParseError(const std::string& text) {
  try {
    ParseCameraJson(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// kExample with `field`'s value text replaced.
std::string WithField(const std::string& field, const std::string& value) {
  std::string text = kExample;
  const auto key = text.find("\"" + field + "\":");
  const auto start = text.find(':', key) + 2;
  const auto end = text.find_first_of(",}", start);
  return text.replace(start, end - start, value);
}

TEST(CameraFile, ParsesFormatsExample) {
  const CameraFile camera = ParseCameraJson(kExample);
  EXPECT_EQ(camera.image_width, 320);
  EXPECT_EQ(camera.image_height, 240);
  EXPECT_DOUBLE_EQ(camera.fx, 277.1);
  EXPECT_DOUBLE_EQ(camera.cy, 120.0);
  ASSERT_TRUE(camera.distortion.has_value());
  ASSERT_TRUE(camera.pose.has_value());
  EXPECT_DOUBLE_EQ(camera.pose->height_m, 1.10);
  EXPECT_DOUBLE_EQ(camera.pose->pitch_deg, -4.0);
}

TEST(CameraFile, DistortionAndPoseAreOptional) {
  const CameraFile camera = ParseCameraJson(
      R"({"image_width": 64, "image_height": 48, "fx": 50, "fy": 50, "cx": 32, "cy": 24})");
  EXPECT_FALSE(camera.distortion.has_value());
  EXPECT_FALSE(camera.pose.has_value());
}

TEST(CameraFile, RoundTripsThroughFile) {
  testing::TempDir dir;
  CameraFile camera = ParseCameraJson(kExample);
  camera.distortion = std::array<double, 5>{0.1, -0.02, 0.001, 0.0005, 1e-6};
  camera.fx = 1.0 / 3.0 * 1000;
  WriteCameraFile(dir.File("camera.json"), camera);
  EXPECT_EQ(ReadCameraFile(dir.File("camera.json")), camera);
  camera.pose.reset();
  camera.distortion.reset();
  WriteCameraFile(dir.File("camera.json"), camera);
  EXPECT_EQ(ReadCameraFile(dir.File("camera.json")), camera);
}

TEST(CameraFile, NegativeFocalLengthNamesFieldAndValue) {
  EXPECT_EQ(ParseError(WithField("fx", "-3")), "camera.json: .fx must be a positive number, got -3");
  EXPECT_EQ(ParseError(WithField("fy", "0")), "camera.json: .fy must be a positive number, got 0");
}

TEST(CameraFile, MalformedJsonIsInputError) {
  const std::string message = ParseError("{\"fx\": 3,,}");
  EXPECT_EQ(message.rfind("camera.json: malformed JSON: ", 0), 0u) << message;
  EXPECT_NE(ParseError(""), "");
  EXPECT_NE(ParseError("[1, 2]"), "");
  EXPECT_EQ(ParseError("[1, 2]"), "camera.json: . must be an object, got an array of 2");
}

TEST(CameraFile, MissingFieldIsNamed) {
  EXPECT_EQ(ParseError(R"({"image_width": 320, "image_height": 240, "fx": 1, "fy": 1, "cx": 1})"),
            "camera.json: .cy is missing");
}

TEST(CameraFile, WrongTypesAreNamed) {
  EXPECT_EQ(ParseError(WithField("fx", "\"277\"")),
            "camera.json: .fx must be a positive number, got \"277\"");
  EXPECT_EQ(ParseError(WithField("image_width", "320.5")),
            "camera.json: .image_width must be an integer in [1, 20000], got 320.5");
  EXPECT_EQ(ParseError(R"({"image_width": 64, "image_height": 48, "fx": 50, "fy": 50,
                           "cx": 32, "cy": 24, "pose": []})"),
            "camera.json: .pose must be an object, got an array of 0");
}

TEST(CameraFile, NanLikeValuesAreRejected) {
  EXPECT_EQ(ParseError(WithField("fx", "null")), "camera.json: .fx must be a positive number, got null");
  EXPECT_EQ(ParseError(WithField("fx", "\"NaN\"")),
            "camera.json: .fx must be a positive number, got \"NaN\"");
  EXPECT_NE(ParseError(WithField("fx", "NaN")), "");  // not JSON at all
  const std::string overflow = ParseError(WithField("cx", "1e400"));
  EXPECT_EQ(overflow.rfind("camera.json: ", 0), 0u) << overflow;
  EXPECT_NE(overflow.find("1e400"), std::string::npos) << overflow;
  EXPECT_EQ(ParseError(WithField("fx", "1e300")),
            "camera.json: .fx must be a positive number <= 1000000, got 1e+300");
}

TEST(CameraFile, AbsurdSizesAreRejected) {
  EXPECT_EQ(ParseError(WithField("image_width", "0")),
            "camera.json: .image_width must be an integer in [1, 20000], got 0");
  EXPECT_EQ(ParseError(WithField("image_height", "20001")),
            "camera.json: .image_height must be an integer in [1, 20000], got 20001");
  EXPECT_EQ(ParseError(WithField("image_height", "18446744073709551615")),
            "camera.json: .image_height must be an integer in [1, 20000], got 18446744073709551615");
}

TEST(CameraFile, DistortionOfWrongLengthIsRejected) {
  std::string text = kExample;
  text.replace(text.find("[0, 0, 0, 0, 0]"), 15, "[0, 0, 0, 0]");
  EXPECT_EQ(ParseError(text),
            "camera.json: .distortion must be 5 numbers (k1, k2, p1, p2, k3), got 4");
}

TEST(CameraFile, BadPoseIsNamed) {
  std::string text = kExample;
  text.replace(text.find("-4.0"), 4, "-120");
  EXPECT_EQ(ParseError(text), "camera.json: .pose.pitch_deg must be a number in [-90, 90], got -120");
}

TEST(CameraFile, FileErrorsNameThePath) {
  testing::TempDir dir;
  const std::string path = dir.Write("camera.json", "{");
  try {
    ReadCameraFile(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": malformed JSON", 0), 0u) << e.what();
  }
  EXPECT_THROW(ReadCameraFile(dir.File("none.json")), InputError);
}

TEST(CameraFile, WriterRefusesInvalidCamera) {
  testing::TempDir dir;
  CameraFile camera = ParseCameraJson(kExample);
  camera.fx = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WriteCameraFile(dir.File("camera.json"), camera), LogicError);
  EXPECT_TRUE(dir.Entries().empty());
}

}  // namespace
}  // namespace takeoff::io
