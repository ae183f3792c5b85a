// The JSON readers that ArchiveParser's files share (archive_parser*.cpp): members, extension
// objects, versions, and the checked integers and indices of the glTF and of the extension.
// Internal to the parser; nothing outside format/container includes it.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include <nlohmann/json.hpp>

#include "format/container/diagnostics.h"
#include "format/container/json_io.h"
#include "format/container/limits.h"

namespace trillium::format::detail {

inline constexpr const char* kDraco = "KHR_draco_mesh_compression";

// The member `key` of obj, or nullptr (also when obj is not an object).
inline const nlohmann::json* member(const nlohmann::json& obj, std::string_view key) {
  if (!obj.is_object()) return nullptr;
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

// The extension object `name` of obj["extensions"], if any.
inline const nlohmann::json* extension_of(const nlohmann::json& obj, std::string_view name) {
  const nlohmann::json* exts = member(obj, "extensions");
  return exts ? member(*exts, name) : nullptr;
}

// "MAJOR.MINOR" with no leading zeros and at most 6 digits each (glTF's and the extension's).
bool parse_version(const std::string& s, int* major, int* minor);

// An integer of the extension's JSON, read through the one checked path (json_io.h): integral and
// within [min, max], which repeats the schema's range and must fit T. The schema has already
// bounded the value, so a failure here is a gap in the schema, reported (TRL_JSON_TYPE) instead of
// converted. An absent optional member leaves *out untouched.
template <class T>
bool read_integer(JsonFields& f, const nlohmann::json& obj, std::string_view key,
                  const std::string& pointer, bool required, int64_t min, int64_t max, T* out) {
  if (!std::in_range<T>(min) || !std::in_range<T>(max)) {
    throw std::logic_error("read_integer: range of '" + std::string(key) + "' exceeds its type");
  }
  int64_t v = 0;
  if (!obj.contains(key)) return f.integer(obj, key, pointer, required, min, max, &v);
  if (!f.integer(obj, key, pointer, required, min, max, &v)) return false;
  *out = static_cast<T>(v);
  return true;
}

// An id (an index into an array of the extension or of the glTF): 0..limits::kMaxId.
inline bool read_id(JsonFields& f, const nlohmann::json& obj, std::string_view key,
                    const std::string& pointer, bool required, int64_t* out) {
  return read_integer(f, obj, key, pointer, required, 0, limits::kMaxId, out);
}

// A glTF index into an array of `size` elements; one out of range is reported (TRL_GLTF_INDEX)
// and leaves *out at -1.
bool read_index(JsonFields& f, Diagnostics& diag, const nlohmann::json& obj, const char* key,
                const std::string& at, size_t size, bool required, int64_t* out);

}  // namespace trillium::format::detail
