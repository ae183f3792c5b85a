// Internal: reading a JSON document with the place of every value, so each error names the
// file and the JSON pointer (RFC 6901) of the problem, and unknown or duplicate keys are errors.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <nlohmann/json.hpp>

#include "format/scene/scene.h"

namespace trillium::scene::detail {

using nlohmann::json;

// Parses text; a syntax error or a duplicate key throws SceneError naming the file and the line
// and column (syntax) or the JSON pointer (duplicate key).
json parse_json_strict(const std::filesystem::path& file, std::string_view text);

// RFC 6901 escaping of one reference token ("~" -> "~0", "/" -> "~1").
std::string pointer_token(std::string_view key);

// A value and where it is.
class Value {
 public:
  Value(const std::filesystem::path& file, const json& j, std::string pointer)
      : file_(&file), j_(&j), pointer_(std::move(pointer)) {}

  const json& raw() const { return *j_; }
  const std::string& pointer() const { return pointer_; }
  const std::filesystem::path& file() const { return *file_; }
  [[noreturn]] void fail(const std::string& problem) const;

  // An object whose keys are all in `allowed` (else: "<ptr>/<key>: unknown key ..." with a
  // suggestion for near misses).
  void expect_object(const std::vector<std::string>& allowed) const;
  bool has(const std::string& key) const { return j_->is_object() && j_->contains(key); }
  Value operator[](const std::string& key) const;  // must exist (else "missing key")
  Value at(size_t index) const;                    // arrays
  size_t size() const { return j_->size(); }

  std::string string() const;
  double number() const;
  double positive() const;      // > 0
  double non_negative() const;  // >= 0
  double in_range(double lo, double hi, bool lo_open, bool hi_open, const char* what) const;
  int integer(int lo, int hi) const;   // an integral number in [lo, hi]
  glm::dvec3 vec3() const;             // [x, y, z]
  glm::dvec3 colour(double hi) const;  // [r, g, b], each in [0, hi]
  // A file name, resolved against base_dir, that must exist; ext_allowed lists lower-case
  // extensions with the dot (empty: any).
  std::filesystem::path existing_file(const std::filesystem::path& base_dir,
                                      std::initializer_list<const char*> ext_allowed) const;

 private:
  const std::filesystem::path* file_;
  const json* j_;
  std::string pointer_;
};

// "a number", "a string", ... and the value itself, for messages ("got -1", "got a string").
std::string describe(const json& j);

}  // namespace trillium::scene::detail
