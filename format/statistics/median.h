// The median of a list of timings (the sweep's and the player's frame times): the middle value,
// or for an even count the mean of the two middle values. Empty lists have none, so each caller
// says what an empty list reports (the sweep NaN, the player's JSON 0).
#pragma once

#include <algorithm>
#include <optional>
#include <vector>

namespace trillium::statistics {

inline std::optional<double> median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const size_t mid = v.size() / 2;
  return v.size() % 2 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
}

}  // namespace trillium::statistics
