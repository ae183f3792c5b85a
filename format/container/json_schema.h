// A checker for the subset of JSON Schema (draft 2020-12) that the extension's schema files in
// format/spec/schema/ use, so the files themselves are what the reader and the validator enforce.
//
// Supported keywords: $schema $id $ref $defs $comment title description default examples,
// type enum const, properties required additionalProperties minProperties maxProperties,
// items minItems maxItems uniqueItems, minimum maximum exclusiveMinimum exclusiveMaximum
// multipleOf, minLength maxLength pattern, allOf anyOf oneOf not if then else. A schema using any
// other keyword is refused when it is added (std::invalid_argument), so no keyword the files rely
// on is silently ignored. "$ref" names another schema of the set by its "$id" (a file name),
// optionally with a "#/$defs/NAME" fragment, or "#/$defs/NAME" inside the same file.
//
// Patterns are ECMAScript regular expressions run only on strings of at most 256 characters
// (longer ones fail the pattern), so a hostile string cannot make matching slow.
#pragma once

#include <map>
#include <regex>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "format/container/diagnostics.h"

namespace trillium::format {

struct SchemaCheckOptions {
  // Properties an object's schema ("type": "object" with "properties") does not list, except
  // "extensions" and "extras", are reported as TRL_UNEXPECTED_PROPERTY with this severity; they
  // never make the value invalid (a newer minor version may add optional properties).
  bool report_unknown_properties = true;
  Severity unknown_property_severity = Severity::kWarning;
};

class SchemaSet {
 public:
  // The schema's "$id" must be its file name (e.g. "coefficientSet.schema.json").
  void add(const nlohmann::json& schema);
  bool contains(std::string_view id) const { return schemas_.count(std::string(id)) > 0; }

  // The extension's schemas as built into this library from format/spec/schema/.
  static const SchemaSet& embedded();

  // Checks `value` (found at `pointer` of the glTF JSON) against the schema `id`; reports every
  // violation (TRL_SCHEMA_*) and returns whether the value is valid.
  bool check(std::string_view id, const nlohmann::json& value, const std::string& pointer,
             Diagnostics& diag, const SchemaCheckOptions& options = {}) const;

 private:
  friend class SchemaWalker;
  const nlohmann::json* resolve(const std::string& ref, const std::string& base_id,
                                std::string* target_id) const;
  std::map<std::string, nlohmann::json, std::less<>> schemas_;
  std::map<std::string, std::regex, std::less<>> patterns_;
};

}  // namespace trillium::format
