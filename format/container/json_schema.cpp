#include "format/container/json_schema.h"

#include <cmath>
#include <regex>
#include <set>
#include <span>
#include <stdexcept>
#include <utility>

namespace trillium::format {
namespace detail {
std::span<const std::pair<std::string_view, std::string_view>> embedded_schema_texts();
}  // namespace detail
namespace {

using nlohmann::json;

const std::set<std::string, std::less<>>& known_keywords() {
  static const std::set<std::string, std::less<>> k = {"$schema",
                                                       "$id",
                                                       "$ref",
                                                       "$defs",
                                                       "$comment",
                                                       "title",
                                                       "description",
                                                       "default",
                                                       "examples",
                                                       "type",
                                                       "enum",
                                                       "const",
                                                       "properties",
                                                       "required",
                                                       "additionalProperties",
                                                       "minProperties",
                                                       "maxProperties",
                                                       "items",
                                                       "minItems",
                                                       "maxItems",
                                                       "uniqueItems",
                                                       "minimum",
                                                       "maximum",
                                                       "exclusiveMinimum",
                                                       "exclusiveMaximum",
                                                       "multipleOf",
                                                       "minLength",
                                                       "maxLength",
                                                       "pattern",
                                                       "allOf",
                                                       "anyOf",
                                                       "oneOf",
                                                       "not",
                                                       "if",
                                                       "then",
                                                       "else"};
  return k;
}

constexpr size_t kMaxPatternInput = 256;
constexpr int kMaxRefDepth = 64;

void check_keywords(const json& s, const std::string& where,
                    std::map<std::string, std::regex, std::less<>>& patterns) {
  if (s.is_boolean()) return;
  if (!s.is_object())
    throw std::invalid_argument(where + ": a schema must be an object or boolean");
  for (const auto& [key, value] : s.items()) {
    if (!known_keywords().count(key)) {
      throw std::invalid_argument(where + ": keyword '" + key +
                                  "' is outside the supported subset");
    }
    const std::string here = where + "/" + key;
    if (key == "properties" || key == "$defs") {
      for (const auto& [name, sub] : value.items())
        check_keywords(sub, here + "/" + name, patterns);
    } else if (key == "items" || key == "additionalProperties" || key == "not" || key == "if" ||
               key == "then" || key == "else") {
      check_keywords(value, here, patterns);
    } else if (key == "allOf" || key == "anyOf" || key == "oneOf") {
      for (size_t i = 0; i < value.size(); ++i) {
        check_keywords(value[i], here + "/" + std::to_string(i), patterns);
      }
    } else if (key == "pattern") {
      // Compiled once, when the schema is added; checks only read them.
      const std::string p = value.get<std::string>();
      if (!patterns.count(p)) patterns.emplace(p, std::regex(p, std::regex::ECMAScript));
    }
  }
}

bool is_integer(const json& v) {
  if (v.is_number_integer()) return true;
  if (!v.is_number_float()) return false;
  const double d = v.get<double>();
  return std::isfinite(d) && d == std::floor(d);
}

bool has_type(const json& v, std::string_view t) {
  if (t == "object") return v.is_object();
  if (t == "array") return v.is_array();
  if (t == "string") return v.is_string();
  if (t == "integer") return is_integer(v);
  if (t == "number") return v.is_number();
  if (t == "boolean") return v.is_boolean();
  if (t == "null") return v.is_null();
  return false;
}

std::string short_dump(const json& v) {
  std::string s = v.dump();
  if (s.size() > 64) s = s.substr(0, 61) + "...";
  return s;
}

}  // namespace

class SchemaWalker {
 public:
  SchemaWalker(const SchemaSet& set, Diagnostics* diag, const SchemaCheckOptions& options)
      : set_(set), diag_(diag), options_(options) {}

  bool check(const json& s, const std::string& base, const json& v, const std::string& ptr,
             int depth) {
    if (s.is_boolean()) {
      if (!s.get<bool>()) fail("TRL_SCHEMA_MISMATCH", ptr, "no value is allowed here");
      return s.get<bool>();
    }
    if (depth > kMaxRefDepth) throw std::logic_error("schema $ref chain too deep at " + ptr);
    bool ok = true;
    if (const auto it = s.find("$ref"); it != s.end()) {
      std::string target;
      const json* sub = set_.resolve(it->get<std::string>(), base, &target);
      if (!sub) throw std::logic_error("unresolved schema $ref " + it->get<std::string>());
      ok &= check(*sub, target, v, ptr, depth + 1);
    }
    if (const auto it = s.find("type"); it != s.end()) {
      bool match = false;
      if (it->is_string()) {
        match = has_type(v, it->get<std::string>());
      } else {
        for (const auto& t : *it) match |= has_type(v, t.get<std::string>());
      }
      if (!match) {
        fail("TRL_SCHEMA_TYPE", ptr, "expected " + it->dump() + ", found " + v.type_name());
        return false;  // the other keywords would only repeat the mismatch
      }
    }
    if (const auto it = s.find("enum"); it != s.end()) {
      bool match = false;
      for (const auto& e : *it) match |= (e == v);
      if (!match) {
        ok = fail("TRL_SCHEMA_VALUE", ptr, short_dump(v) + " is not one of " + short_dump(*it));
      }
    }
    if (const auto it = s.find("const"); it != s.end() && *it != v) {
      ok = fail("TRL_SCHEMA_VALUE", ptr, short_dump(v) + " must be " + short_dump(*it));
    }
    if (v.is_number()) ok &= check_number(s, v, ptr);
    if (v.is_string()) ok &= check_string(s, v, ptr);
    if (v.is_array()) ok &= check_array(s, base, v, ptr, depth);
    if (v.is_object()) ok &= check_object(s, base, v, ptr, depth);
    ok &= check_combinators(s, base, v, ptr, depth);
    return ok;
  }

 private:
  bool fail(std::string_view code, const std::string& ptr, std::string message) {
    if (diag_) diag_->report(code, ptr, std::move(message));
    return false;
  }

  bool silent(const json& s, const std::string& base, const json& v, const std::string& ptr,
              int depth) {
    SchemaWalker quiet(set_, nullptr, options_);
    return quiet.check(s, base, v, ptr, depth + 1);
  }

  bool check_number(const json& s, const json& v, const std::string& ptr) {
    const double x = v.get<double>();
    bool ok = true;
    auto bound = [&](const char* key, auto violates, const char* relation) {
      if (const auto it = s.find(key); it != s.end() && violates(x, it->template get<double>())) {
        ok = fail("TRL_SCHEMA_VALUE_RANGE", ptr,
                  short_dump(v) + " must be " + relation + " " + it->dump());
      }
    };
    bound(
        "minimum", [](double a, double b) { return a < b; }, ">=");
    bound(
        "maximum", [](double a, double b) { return a > b; }, "<=");
    bound(
        "exclusiveMinimum", [](double a, double b) { return a <= b; }, ">");
    bound(
        "exclusiveMaximum", [](double a, double b) { return a >= b; }, "<");
    if (const auto it = s.find("multipleOf"); it != s.end()) {
      const double q = x / it->get<double>();
      if (!std::isfinite(q) || q != std::floor(q)) {
        ok = fail("TRL_SCHEMA_VALUE_RANGE", ptr,
                  short_dump(v) + " must be a multiple of " + it->dump());
      }
    }
    return ok;
  }

  bool check_string(const json& s, const json& v, const std::string& ptr) {
    const std::string& str = v.get_ref<const std::string&>();
    // Lengths count code points, as JSON Schema does.
    size_t length = 0;
    for (unsigned char c : str) length += (c & 0xc0) != 0x80;
    bool ok = true;
    if (const auto it = s.find("minLength"); it != s.end() && length < it->get<uint64_t>()) {
      ok = fail("TRL_SCHEMA_STRING_LENGTH", ptr,
                "string of length " + std::to_string(length) + " is shorter than " + it->dump());
    }
    if (const auto it = s.find("maxLength"); it != s.end() && length > it->get<uint64_t>()) {
      ok = fail("TRL_SCHEMA_STRING_LENGTH", ptr,
                "string of length " + std::to_string(length) + " is longer than " + it->dump());
    }
    if (const auto it = s.find("pattern"); it != s.end()) {
      const auto& re = set_.patterns_.at(it->get<std::string>());
      if (str.size() > kMaxPatternInput || !std::regex_search(str, re)) {
        ok = fail("TRL_SCHEMA_PATTERN", ptr, short_dump(v) + " does not match " + it->dump());
      }
    }
    return ok;
  }

  bool check_array(const json& s, const std::string& base, const json& v, const std::string& ptr,
                   int depth) {
    bool ok = true;
    if (const auto it = s.find("minItems"); it != s.end() && v.size() < it->get<uint64_t>()) {
      ok = fail("TRL_SCHEMA_ARRAY_LENGTH", ptr,
                std::to_string(v.size()) + " items, at least " + it->dump() + " expected");
    }
    if (const auto it = s.find("maxItems"); it != s.end() && v.size() > it->get<uint64_t>()) {
      ok = fail("TRL_SCHEMA_ARRAY_LENGTH", ptr,
                std::to_string(v.size()) + " items, at most " + it->dump() + " expected");
    }
    if (const auto it = s.find("uniqueItems"); it != s.end() && it->get<bool>()) {
      std::set<json> seen;
      for (size_t i = 0; i < v.size(); ++i) {
        if (!seen.insert(v[i]).second) {
          ok = fail("TRL_SCHEMA_VALUE", json_pointer(ptr, i), short_dump(v[i]) + " is repeated");
        }
      }
    }
    if (const auto it = s.find("items"); it != s.end()) {
      for (size_t i = 0; i < v.size(); ++i)
        ok &= check(*it, base, v[i], json_pointer(ptr, i), depth + 1);
    }
    return ok;
  }

  bool check_object(const json& s, const std::string& base, const json& v, const std::string& ptr,
                    int depth) {
    bool ok = true;
    if (const auto it = s.find("required"); it != s.end()) {
      for (const auto& name : *it) {
        if (!v.contains(name.get<std::string>())) {
          ok = fail("TRL_SCHEMA_REQUIRED", json_pointer(ptr, name.get<std::string>()),
                    "required property '" + name.get<std::string>() + "' is missing");
        }
      }
    }
    if (const auto it = s.find("minProperties"); it != s.end() && v.size() < it->get<uint64_t>()) {
      ok = fail("TRL_SCHEMA_ARRAY_LENGTH", ptr, "too few properties");
    }
    if (const auto it = s.find("maxProperties"); it != s.end() && v.size() > it->get<uint64_t>()) {
      ok = fail("TRL_SCHEMA_ARRAY_LENGTH", ptr, "too many properties");
    }
    const auto props = s.find("properties");
    const auto additional = s.find("additionalProperties");
    // Unknown properties are reported only where a schema declares an object ("type": "object"
    // with "properties"), not in the partial schemas of if/then branches.
    const auto type = s.find("type");
    const bool declares_object = props != s.end() && type != s.end() && *type == "object";
    for (const auto& [key, value] : v.items()) {
      const std::string child = json_pointer(ptr, key);
      if (props != s.end()) {
        if (const auto p = props->find(key); p != props->end()) {
          ok &= check(*p, base, value, child, depth + 1);
          continue;
        }
      }
      if (additional != s.end()) {
        ok &= check(*additional, base, value, child, depth + 1);
      } else if (declares_object && key != "extensions" && key != "extras" && diag_ &&
                 options_.report_unknown_properties) {
        diag_->report("TRL_UNEXPECTED_PROPERTY", options_.unknown_property_severity, child,
                      "property '" + key + "' is not defined by the schema (ignored)");
      }
    }
    return ok;
  }

  bool check_combinators(const json& s, const std::string& base, const json& v,
                         const std::string& ptr, int depth) {
    bool ok = true;
    if (const auto it = s.find("allOf"); it != s.end()) {
      for (const auto& sub : *it) ok &= check(sub, base, v, ptr, depth + 1);
    }
    if (const auto it = s.find("anyOf"); it != s.end()) {
      bool any = false;
      for (const auto& sub : *it) any = any || silent(sub, base, v, ptr, depth);
      if (!any) ok = fail("TRL_SCHEMA_MISMATCH", ptr, "value matches none of the anyOf schemas");
    }
    if (const auto it = s.find("oneOf"); it != s.end()) {
      size_t matches = 0;
      for (const auto& sub : *it) matches += silent(sub, base, v, ptr, depth);
      if (matches != 1) {
        ok = fail("TRL_SCHEMA_MISMATCH", ptr,
                  "value matches " + std::to_string(matches) + " of the oneOf schemas, not 1");
      }
    }
    if (const auto it = s.find("not"); it != s.end() && silent(*it, base, v, ptr, depth)) {
      ok = fail("TRL_SCHEMA_MISMATCH", ptr, "value matches a schema it must not match");
    }
    if (const auto it = s.find("if"); it != s.end()) {
      const bool cond = silent(*it, base, v, ptr, depth);
      const auto branch = s.find(cond ? "then" : "else");
      if (branch != s.end()) ok &= check(*branch, base, v, ptr, depth + 1);
    }
    return ok;
  }

  const SchemaSet& set_;
  Diagnostics* diag_;
  const SchemaCheckOptions& options_;
};

void SchemaSet::add(const json& schema) {
  if (!schema.is_object() || !schema.contains("$id") || !schema["$id"].is_string()) {
    throw std::invalid_argument("a schema needs a string \"$id\"");
  }
  const std::string id = schema["$id"].get<std::string>();
  check_keywords(schema, id, patterns_);
  schemas_[id] = schema;
}

const json* SchemaSet::resolve(const std::string& ref, const std::string& base,
                               std::string* target) const {
  const size_t hash = ref.find('#');
  const std::string file = hash == std::string::npos ? ref : ref.substr(0, hash);
  const std::string fragment = hash == std::string::npos ? "" : ref.substr(hash + 1);
  *target = file.empty() ? base : file;
  const auto it = schemas_.find(*target);
  if (it == schemas_.end()) return nullptr;
  if (fragment.empty()) return &it->second;
  try {
    const json& sub = it->second.at(json::json_pointer(fragment));
    return &sub;
  } catch (const json::exception&) {
    return nullptr;
  }
}

const SchemaSet& SchemaSet::embedded() {
  static const SchemaSet set = [] {
    SchemaSet s;
    for (const auto& [name, text] : detail::embedded_schema_texts()) {
      json schema = json::parse(text);
      if (schema.value("$id", std::string()) != name) {
        throw std::logic_error("schema " + std::string(name) + " has a different $id");
      }
      s.add(schema);
    }
    return s;
  }();
  return set;
}

bool SchemaSet::check(std::string_view id, const json& value, const std::string& pointer,
                      Diagnostics& diag, const SchemaCheckOptions& options) const {
  const auto it = schemas_.find(id);
  if (it == schemas_.end()) throw std::logic_error("no schema " + std::string(id));
  SchemaWalker walker(*this, &diag, options);
  return walker.check(it->second, it->first, value, pointer, 0);
}

}  // namespace trillium::format
