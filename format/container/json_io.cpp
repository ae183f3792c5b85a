#include "format/container/json_io.h"

#include <cmath>

#include "format/container/limits.h"

namespace trillium::format {
namespace {

// Deepest nesting outside strings, or the offset where kMaxJsonDepth is exceeded.
std::optional<size_t> depth_violation(std::span<const uint8_t> text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const uint8_t c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limits::kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::nullopt;
}

std::string type_name(const nlohmann::json& v) {
  return v.type_name();
}

}  // namespace

std::optional<nlohmann::json> parse_guarded(std::span<const uint8_t> text, uint64_t file_offset,
                                            Diagnostics& diag) {
  if (text.size() > limits::kMaxJsonBytes) {
    diag.report("TRL_JSON_TOO_LARGE", "",
                "JSON chunk of " + std::to_string(text.size()) + " bytes; the cap is " +
                    std::to_string(limits::kMaxJsonBytes),
                file_offset);
    return std::nullopt;
  }
  if (text.size() >= 3 && text[0] == 0xef && text[1] == 0xbb && text[2] == 0xbf) {
    diag.report("TRL_JSON_INVALID", "", "JSON starts with a UTF-8 byte-order mark", file_offset);
    return std::nullopt;
  }
  if (const auto at = depth_violation(text)) {
    diag.report("TRL_JSON_TOO_DEEP", "",
                "JSON nests deeper than " + std::to_string(limits::kMaxJsonDepth) + " levels",
                file_offset + *at);
    return std::nullopt;
  }
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    const uint64_t at = e.byte > 0 ? e.byte - 1 : 0;
    diag.report("TRL_JSON_INVALID", "", std::string("invalid JSON: ") + e.what(), file_offset + at);
  } catch (const nlohmann::json::exception& e) {
    diag.report("TRL_JSON_INVALID", "", std::string("invalid JSON: ") + e.what(), file_offset);
  }
  return std::nullopt;
}

const nlohmann::json* JsonFields::object(const nlohmann::json& parent, std::string_view key,
                                         const std::string& pointer, bool required) {
  const std::string ptr = json_pointer(pointer, key);
  const auto it = parent.find(key);
  if (it == parent.end()) {
    if (required) diag_.report(code_, ptr, "required object '" + std::string(key) + "' is missing");
    return nullptr;
  }
  if (!it->is_object()) {
    diag_.report(code_, ptr, "expected an object, found " + type_name(*it));
    return nullptr;
  }
  return &*it;
}

const nlohmann::json* JsonFields::array(const nlohmann::json& parent, std::string_view key,
                                        const std::string& pointer, bool required,
                                        uint64_t max_items) {
  const std::string ptr = json_pointer(pointer, key);
  const auto it = parent.find(key);
  if (it == parent.end()) {
    if (required) diag_.report(code_, ptr, "required array '" + std::string(key) + "' is missing");
    return nullptr;
  }
  if (!it->is_array()) {
    diag_.report(code_, ptr, "expected an array, found " + type_name(*it));
    return nullptr;
  }
  if (it->size() > max_items) {
    diag_.report("TRL_LIMIT", ptr,
                 std::to_string(it->size()) + " elements; the cap is " + std::to_string(max_items));
    return nullptr;
  }
  return &*it;
}

std::optional<int64_t> checked_integer(const nlohmann::json& v, int64_t min, int64_t max) {
  int64_t value;
  if (v.is_number_unsigned()) {
    const uint64_t u = v.get<uint64_t>();
    if (u > static_cast<uint64_t>(INT64_MAX)) return std::nullopt;
    value = static_cast<int64_t>(u);
  } else if (v.is_number_integer()) {
    value = v.get<int64_t>();
  } else if (v.is_number_float()) {
    const double d = v.get<double>();
    // |d| < 2^53: every such integral double converts exactly (and well inside int64).
    if (!std::isfinite(d) || d != std::floor(d) || std::fabs(d) >= 9007199254740992.0) {
      return std::nullopt;
    }
    value = static_cast<int64_t>(d);
  } else {
    return std::nullopt;
  }
  if (value < min || value > max) return std::nullopt;
  return value;
}

bool JsonFields::integer_value(const nlohmann::json& v, const std::string& ptr, int64_t min,
                               int64_t max, int64_t* out) {
  std::string range = "[";  // built by appends: GCC 12 misreads "[" + std::string (-Wrestrict)
  range.append(std::to_string(min)).append(", ").append(std::to_string(max)).append("]");
  if (!v.is_number()) {
    diag_.report(code_, ptr, "expected an integer in " + range + ", found " + type_name(v));
    return false;
  }
  const std::optional<int64_t> value = checked_integer(v, min, max);
  if (!value) {
    diag_.report(code_, ptr,
                 "expected an integer in " + range + ", found " + v.dump().substr(0, 64));
    return false;
  }
  *out = *value;
  return true;
}

bool JsonFields::integer(const nlohmann::json& parent, std::string_view key,
                         const std::string& pointer, bool required, int64_t min, int64_t max,
                         int64_t* out) {
  const std::string ptr = json_pointer(pointer, key);
  const auto it = parent.find(key);
  if (it == parent.end()) {
    if (required) {
      diag_.report(code_, ptr, "required integer '" + std::string(key) + "' is missing");
      return false;
    }
    return true;
  }
  return integer_value(*it, ptr, min, max, out);
}

bool JsonFields::number(const nlohmann::json& parent, std::string_view key,
                        const std::string& pointer, bool required, double* out) {
  const std::string ptr = json_pointer(pointer, key);
  const auto it = parent.find(key);
  if (it == parent.end()) {
    if (required) {
      diag_.report(code_, ptr, "required number '" + std::string(key) + "' is missing");
      return false;
    }
    return true;
  }
  if (!it->is_number()) {
    diag_.report(code_, ptr, "expected a number, found " + type_name(*it));
    return false;
  }
  *out = it->get<double>();
  return true;
}

bool JsonFields::string(const nlohmann::json& parent, std::string_view key,
                        const std::string& pointer, bool required, std::string* out) {
  const std::string ptr = json_pointer(pointer, key);
  const auto it = parent.find(key);
  if (it == parent.end()) {
    if (required) {
      diag_.report(code_, ptr, "required string '" + std::string(key) + "' is missing");
      return false;
    }
    return true;
  }
  if (!it->is_string()) {
    diag_.report(code_, ptr, "expected a string, found " + type_name(*it));
    return false;
  }
  *out = it->get<std::string>();
  return true;
}

}  // namespace trillium::format
