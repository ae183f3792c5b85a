#include "format/scene/json_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace trillium::scene::detail {
namespace {

// Levenshtein distance, for "did you mean" on unknown keys.
size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string format_number(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

}  // namespace

std::string pointer_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::string: {
      std::string s = j.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "a string (\"" + s + "\")";
    }
    case json::value_t::array:
      return "an array of " + std::to_string(j.size());
    case json::value_t::object:
      return "an object";
    case json::value_t::null:
      return "null";
    default:
      return j.dump();  // numbers and booleans as written
  }
}

json parse_json_strict(const std::filesystem::path& file, std::string_view text) {
  // Duplicate keys: nlohmann keeps the last silently, so the parser callback tracks the path and
  // the keys seen in every open object.
  struct Frame {
    bool array = false;
    size_t index = 0;
    std::string key;
    std::set<std::string> keys;
  };
  std::vector<Frame> stack;
  std::string duplicate;  // pointer of the first duplicate key
  auto path = [&](size_t frames) {
    std::string p;
    for (size_t i = 0; i < frames; ++i) {
      p += "/" + (stack[i].array ? std::to_string(stack[i].index) : pointer_token(stack[i].key));
    }
    return p;
  };
  auto after_value = [&] {
    if (!stack.empty() && stack.back().array) ++stack.back().index;
  };
  json::parser_callback_t cb = [&](int, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        stack.push_back({});
        break;
      case json::parse_event_t::array_start:
        stack.push_back({true, 0, {}, {}});
        break;
      case json::parse_event_t::key: {
        Frame& f = stack.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second && duplicate.empty()) duplicate = path(stack.size());
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        after_value();
        break;
      case json::parse_event_t::value:
        after_value();
        break;
    }
    return true;
  };
  json j;
  try {
    j = json::parse(text.begin(), text.end(), cb);
  } catch (const json::parse_error& e) {
    // Line and column of the byte where parsing stopped (1-based).
    const size_t byte = std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const size_t line = 1 + std::count(text.begin(), text.begin() + byte, '\n');
    const size_t line_start = text.rfind('\n', byte == 0 ? 0 : byte - 1);
    const size_t column =
        byte - (line_start == std::string_view::npos || byte == 0 ? 0 : line_start + 1) + 1;
    std::string msg = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 5: syntax error ..." ->
    // "syntax error ...": the place is given separately.
    if (const size_t colon = msg.find(": ", msg.find("parse error")); colon != std::string::npos) {
      msg = msg.substr(colon + 2);
    }
    throw SceneError(file, "line " + std::to_string(line) + ", column " + std::to_string(column),
                     "invalid JSON: " + msg);
  }
  if (!duplicate.empty()) throw SceneError(file, duplicate, "duplicate key");
  return j;
}

void Value::fail(const std::string& problem) const {
  throw SceneError(*file_, pointer_.empty() ? "/" : pointer_, problem);
}

void Value::expect_object(const std::vector<std::string>& allowed) const {
  if (!j_->is_object()) fail("expected an object, got " + describe(*j_));
  for (const auto& [key, value] : j_->items()) {
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string best;
    size_t best_d = 3;  // suggest only near misses (up to 2 edits)
    for (const std::string& a : allowed) {
      const size_t d = edit_distance(key, a);
      if (d < best_d) best_d = d, best = a;
    }
    std::string known;
    for (const std::string& a : allowed) known += (known.empty() ? "" : ", ") + a;
    Value(*file_, value, pointer_ + "/" + pointer_token(key))
        .fail("unknown key '" + key + "'" +
              (best.empty() ? "" : " (did you mean '" + best + "'?)") + "; allowed here: " + known);
  }
}

Value Value::operator[](const std::string& key) const {
  if (!j_->is_object()) fail("expected an object, got " + describe(*j_));
  auto it = j_->find(key);
  if (it == j_->end()) fail("missing key '" + key + "'");
  return Value(*file_, *it, pointer_ + "/" + pointer_token(key));
}

Value Value::at(size_t index) const {
  return Value(*file_, (*j_)[index], pointer_ + "/" + std::to_string(index));
}

std::string Value::string() const {
  if (!j_->is_string()) fail("expected a string, got " + describe(*j_));
  return j_->get<std::string>();
}

double Value::number() const {
  if (!j_->is_number()) fail("expected a number, got " + describe(*j_));
  return j_->get<double>();
}

double Value::positive() const {
  if (!j_->is_number() || !(j_->get<double>() > 0)) {
    fail("expected a positive number, got " + describe(*j_));
  }
  return j_->get<double>();
}

double Value::non_negative() const {
  if (!j_->is_number() || !(j_->get<double>() >= 0)) {
    fail("expected a non-negative number, got " + describe(*j_));
  }
  return j_->get<double>();
}

double Value::in_range(double lo, double hi, bool lo_open, bool hi_open, const char* what) const {
  const std::string range = std::string(lo_open ? "(" : "[") + format_number(lo) + ", " +
                            format_number(hi) + (hi_open ? ")" : "]");
  if (!j_->is_number())
    fail(std::string("expected ") + what + " in " + range + ", got " + describe(*j_));
  const double v = j_->get<double>();
  const bool ok = (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  if (!ok) fail(std::string("expected ") + what + " in " + range + ", got " + describe(*j_));
  return v;
}

int Value::integer(int lo, int hi) const {
  const bool integral =
      j_->is_number_integer() ||
      (j_->is_number_float() && std::floor(j_->get<double>()) == j_->get<double>());
  if (!integral || j_->get<double>() < lo || j_->get<double>() > hi) {
    fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
         describe(*j_));
  }
  return static_cast<int>(j_->get<double>());
}

glm::dvec3 Value::vec3() const {
  if (!j_->is_array() || j_->size() != 3)
    fail("expected an array of 3 numbers, got " + describe(*j_));
  return {at(0).number(), at(1).number(), at(2).number()};
}

glm::dvec3 Value::colour(double hi) const {
  if (!j_->is_array() || j_->size() != 3) {
    fail("expected an RGB array of 3 numbers, got " + describe(*j_));
  }
  glm::dvec3 c;
  for (int i = 0; i < 3; ++i) {
    c[i] = std::isinf(hi) ? at(i).non_negative() : at(i).in_range(0, hi, false, false, "a value");
  }
  return c;
}

std::filesystem::path Value::existing_file(const std::filesystem::path& base_dir,
                                           std::initializer_list<const char*> ext_allowed) const {
  const std::string name = string();
  if (name.empty()) fail("expected a file name, got an empty string");
  std::filesystem::path p = std::filesystem::path(name);
  if (p.is_relative()) p = base_dir / p;
  p = p.lexically_normal();
  if (ext_allowed.size() != 0) {
    std::string ext = p.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    bool ok = false;
    std::string list;
    for (const char* e : ext_allowed) {
      ok = ok || ext == e;
      list += (list.empty() ? "" : ", ") + std::string(e);
    }
    if (!ok) fail("unsupported file type '" + p.filename().string() + "' (expected " + list + ")");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) fail("file not found: " + p.string());
  return p;
}

}  // namespace trillium::scene::detail
