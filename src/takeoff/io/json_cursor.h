#pragma once

// Internal to io: a position in a parsed JSON document that validates what it
// finds and throws takeoff::InputError messages naming the file, the JSON path
// and what was expected, e.g.
//   camera.json: .fx must be a positive number, got -3
//   analysis.json: .frames[3].keypoints_2d must be 17 pairs, got 16

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace takeoff::io::internal {

using Json = nlohmann::ordered_json;

// Parses `text`; malformed JSON becomes "<label>: malformed JSON: ...".
Json ParseJsonText(std::string_view text, const std::string& label);

// A validated view of one JSON value. Holds references: the document and the
// label must outlive it.
class JsonCursor {
 public:
  // The root of a document called `label` in messages.
  JsonCursor(const Json& value, const std::string& label) : JsonCursor(value, label, "") {}
  // A piece of a document parsed on its own (one frame of analysis.json),
  // named in messages as if it stood at `path` (".frames[3]") of `label`.
  static JsonCursor AtPath(const Json& value, const std::string& label, std::string path) {
    return JsonCursor(value, label, std::move(path));
  }

  // A required member of this object.
  JsonCursor Field(std::string_view key) const;
  // A member that may be absent or null.
  std::optional<JsonCursor> OptionalField(std::string_view key) const;
  // Element `index` of this array.
  JsonCursor Element(size_t index) const;

  // This value as an array of exactly `size` elements (`what` is the plural
  // in messages: "must be 17 pairs, got 16").
  void ExpectArraySize(size_t size, const std::string& what) const;
  // Number of elements of this array.
  size_t ArraySize() const;
  // This value as an object.
  void ExpectObject() const;

  // A finite number.
  double Number() const;
  // A finite number in [low, high].
  double NumberIn(double low, double high) const;
  // A finite number > 0 and <= high.
  double PositiveNumber(double high) const;
  // An integral number in [low, high].
  int64_t Integer(int64_t low, int64_t high) const;
  // A string.
  std::string String() const;

  // Throws "<label>: <path> must be <expected>, got <value>".
  [[noreturn]] void Fail(const std::string& expected) const;
  // Throws "<label>: <path> <message>".
  [[noreturn]] void FailWith(const std::string& message) const;

  // The JSON path, ".frames[3].com"; "." for the root.
  std::string path() const { return path_.empty() ? "." : path_; }
  // The value under the cursor.
  const Json& value() const { return *value_; }
  // A short rendering of the value for messages.
  std::string Describe() const;

 private:
  JsonCursor(const Json& value, const std::string& label, std::string path)
      : value_(&value), label_(&label), path_(std::move(path)) {}

  const Json* value_;
  const std::string* label_;
  std::string path_;
};

// Throws "<label>: <path> must be <expected>, got <value>" for a free value.
[[noreturn]] void FailAt(const std::string& label, const std::string& path,
                         const std::string& expected);

}  // namespace takeoff::io::internal
