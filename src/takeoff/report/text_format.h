#pragma once

// Small text helpers shared by the overlay, the report page and the history page.

#include <algorithm>
#include <cstdio>
#include <string>
#include <string_view>

namespace takeoff::report {

// `value` through a printf format with one double conversion, e.g. "%.2f".
inline std::string FormatNumber(const char* format, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

// A snake_case name with spaces: "max_split_deg" -> "max split deg".
inline std::string Pretty(std::string_view name) {
  std::string text(name);
  std::replace(text.begin(), text.end(), '_', ' ');
  return text;
}

}  // namespace takeoff::report
