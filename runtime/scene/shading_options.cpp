#include "runtime/scene/shading_options.h"

#include <fmt/core.h>

#include <stdexcept>
#include <string>

namespace trillium::runtime {
namespace {

template <class E, size_t N>
E parse_enum(std::string_view name, const char* what, const std::string_view (&names)[N]) {
  for (size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<E>(i);
  }
  std::string list;
  for (size_t i = 0; i < N; ++i) list += (i ? ", " : "") + std::string(names[i]);
  throw std::invalid_argument(
      fmt::format("unknown {} '{}' (expected one of: {})", what, name, list));
}

constexpr std::string_view kModes[] = {"paper", "wavelet-lookup", "wavelet-table"};
constexpr std::string_view kLookups[] = {"nearest", "interpolate"};
constexpr std::string_view kFilters[] = {"nearest", "bilinear"};
constexpr std::string_view kBackgrounds[] = {"black", "environment"};

}  // namespace

ShadingMode parse_shading_mode(std::string_view n) {
  return parse_enum<ShadingMode>(n, "mode", kModes);
}
std::string_view shading_mode_name(ShadingMode m) {
  return kModes[static_cast<int>(m)];
}
TableLookup parse_table_lookup(std::string_view n) {
  return parse_enum<TableLookup>(n, "table lookup", kLookups);
}
std::string_view table_lookup_name(TableLookup t) {
  return kLookups[static_cast<int>(t)];
}
TexelFilter parse_texel_filter(std::string_view n) {
  return parse_enum<TexelFilter>(n, "texel filter", kFilters);
}
std::string_view texel_filter_name(TexelFilter t) {
  return kFilters[static_cast<int>(t)];
}
Background parse_background(std::string_view n) {
  return parse_enum<Background>(n, "background", kBackgrounds);
}

std::string describe(const ShadingOptions& o) {
  std::string s(shading_mode_name(o.mode));
  if (o.mode == ShadingMode::kPaper) s += fmt::format(" (level {})", o.paper_level);
  if (o.mode != ShadingMode::kWaveletLookup)
    s += fmt::format(", table {}", table_lookup_name(o.table_lookup));
  s += fmt::format(", {} texels, light {}, rotation {} deg, intensity {}",
                   texel_filter_name(o.texel_filter), o.light, o.env_rotation_deg, o.intensity);
  if (o.node_cap > 0) s += fmt::format(", cap {} nodes", o.node_cap);
  s += fmt::format(", bands <= {}", o.band_limit);
  return s;
}

}  // namespace trillium::runtime
