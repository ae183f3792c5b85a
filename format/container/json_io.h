// Guarded JSON parsing and typed access with JSON pointers, shared by the reader and validator.
//
// parse_guarded() refuses, before the (recursive) parser runs, a text that is too large or nests
// deeper than limits::kMaxJsonDepth, and one that starts with a byte-order mark (glTF forbids
// it). Parse errors are reported with the byte offset of the file they occur at.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "format/container/diagnostics.h"

namespace trillium::format {

// `file_offset` is where the text starts in the file (for the reported offsets). Returns nullopt
// after reporting an error.
std::optional<nlohmann::json> parse_guarded(std::span<const uint8_t> text, uint64_t file_offset,
                                            Diagnostics& diag);

// The one path every integer of an archive's JSON takes: the value is a JSON number that is
// integral (3.0 counts, as in JSON Schema; 3.5, 1e300 beyond int64 and non-numbers do not) and
// lies in [min, max]. Never converts a double that does not fit: no undefined behaviour for
// 1e19. nullopt otherwise.
std::optional<int64_t> checked_integer(const nlohmann::json& v, int64_t min, int64_t max);

// Typed members of a JSON object, each reporting TRL_JSON_TYPE (wrong type, missing when
// required, out of range) with the member's pointer and returning false / nullptr.
class JsonFields {
 public:
  JsonFields(Diagnostics& diag, std::string_view code = "TRL_JSON_TYPE")
      : diag_(diag), code_(code) {}

  // nullptr when absent (reported when required) or of another type (reported).
  const nlohmann::json* object(const nlohmann::json& parent, std::string_view key,
                               const std::string& pointer, bool required);
  const nlohmann::json* array(const nlohmann::json& parent, std::string_view key,
                              const std::string& pointer, bool required, uint64_t max_items);
  // Integers in [min, max]; an absent optional member leaves *out untouched and returns true.
  bool integer(const nlohmann::json& parent, std::string_view key, const std::string& pointer,
               bool required, int64_t min, int64_t max, int64_t* out);
  bool number(const nlohmann::json& parent, std::string_view key, const std::string& pointer,
              bool required, double* out);
  bool string(const nlohmann::json& parent, std::string_view key, const std::string& pointer,
              bool required, std::string* out);
  // An array element that must be an integer in [min, max].
  bool integer_value(const nlohmann::json& value, const std::string& pointer, int64_t min,
                     int64_t max, int64_t* out);

 private:
  Diagnostics& diag_;
  std::string_view code_;
};

}  // namespace trillium::format
