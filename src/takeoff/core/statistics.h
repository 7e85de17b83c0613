#pragma once

// Small robust statistics shared by the layers.

#include <algorithm>
#include <cstddef>
#include <limits>
#include <vector>

namespace takeoff {

// The median of `values` (the mean of the two middle ones for an even
// count); NaN for none. Takes a copy: it reorders its argument.
inline double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  double median = values[mid];
  if (values.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(values.begin(), values.begin() + mid));
  }
  return median;
}

// The upper median of `values`: the middle one for an odd count, the upper
// of the two middle ones for an even count (no averaging, so the result is
// always one of the values); NaN for none. Takes a copy: it reorders its
// argument.
inline double UpperMedian(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

}  // namespace takeoff
