#include "takeoff/io/json_cursor.h"

#include <cmath>
#include <sstream>

#include "takeoff/core/error.h"

namespace takeoff::io::internal {
namespace {

// "[json.exception.parse_error.101] parse error at line 1, ..." -> "parse error at line 1, ...".
std::string StripJsonPrefix(const std::string& message) {
  if (!message.empty() && message[0] == '[') {
    const auto end = message.find("] ");
    if (end != std::string::npos) return message.substr(end + 2);
  }
  return message;
}

std::string FormatNumber(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

}  // namespace

Json ParseJsonText(std::string_view text, const std::string& label) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(label + ": malformed JSON: " + StripJsonPrefix(e.what()));
  }
}

void FailAt(const std::string& label, const std::string& path, const std::string& expected) {
  throw InputError(label + ": " + path + " must be " + expected);
}

std::string JsonCursor::Describe() const {
  const Json& v = *value_;
  if (v.is_number_float()) return FormatNumber(v.get<double>());
  if (v.is_array()) return "an array of " + std::to_string(v.size());
  if (v.is_object()) return "an object";
  std::string text = v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

void JsonCursor::Fail(const std::string& expected) const {
  throw InputError(*label_ + ": " + path() + " must be " + expected + ", got " + Describe());
}

void JsonCursor::FailWith(const std::string& message) const {
  throw InputError(*label_ + ": " + path() + " " + message);
}

void JsonCursor::ExpectObject() const {
  if (!value_->is_object()) Fail("an object");
}

JsonCursor JsonCursor::Field(std::string_view key) const {
  ExpectObject();
  const auto it = value_->find(key);
  const std::string child = path_ + "." + std::string(key);
  if (it == value_->end()) {
    throw InputError(*label_ + ": " + child + " is missing");
  }
  return JsonCursor(*it, *label_, child);
}

std::optional<JsonCursor> JsonCursor::OptionalField(std::string_view key) const {
  ExpectObject();
  const auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return JsonCursor(*it, *label_, path_ + "." + std::string(key));
}

JsonCursor JsonCursor::Element(size_t index) const {
  if (!value_->is_array()) Fail("an array");
  if (index >= value_->size()) {
    FailWith("has no element " + std::to_string(index));
  }
  return JsonCursor((*value_)[index], *label_, path_ + "[" + std::to_string(index) + "]");
}

void JsonCursor::ExpectArraySize(size_t size, const std::string& what) const {
  if (!value_->is_array()) Fail(std::to_string(size) + " " + what);
  if (value_->size() != size) {
    throw InputError(*label_ + ": " + path() + " must be " + std::to_string(size) + " " + what +
                     ", got " + std::to_string(value_->size()));
  }
}

size_t JsonCursor::ArraySize() const {
  if (!value_->is_array()) Fail("an array");
  return value_->size();
}

double JsonCursor::Number() const {
  if (!value_->is_number()) Fail("a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) Fail("a finite number");
  return x;
}

double JsonCursor::NumberIn(double low, double high) const {
  const std::string expected = "a number in [" + FormatNumber(low) + ", " + FormatNumber(high) + "]";
  if (!value_->is_number()) Fail(expected);
  const double x = value_->get<double>();
  if (!(x >= low && x <= high)) Fail(expected);
  return x;
}

double JsonCursor::PositiveNumber(double high) const {
  const std::string expected = "a positive number";
  if (!value_->is_number()) Fail(expected);
  const double x = value_->get<double>();
  if (!(x > 0)) Fail(expected);
  if (!(x <= high)) Fail("a positive number <= " + FormatNumber(high));
  return x;
}

int64_t JsonCursor::Integer(int64_t low, int64_t high) const {
  const std::string expected =
      "an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]";
  if (value_->is_number_integer()) {
    // Unsigned values above int64 range are caught by the range check on the double.
    if (value_->is_number_unsigned() &&
        value_->get<uint64_t>() > static_cast<uint64_t>(high)) {
      Fail(expected);
    }
    const int64_t x = value_->get<int64_t>();
    if (x < low || x > high) Fail(expected);
    return x;
  }
  if (value_->is_number_float()) {
    const double x = value_->get<double>();
    if (std::isfinite(x) && x == std::floor(x) && x >= static_cast<double>(low) &&
        x <= static_cast<double>(high)) {
      return static_cast<int64_t>(x);
    }
  }
  Fail(expected);
}

std::string JsonCursor::String() const {
  if (!value_->is_string()) Fail("a string");
  return value_->get<std::string>();
}

}  // namespace takeoff::io::internal
