// A small well-formedness check for the sweep's SVG (no XML library in the dependency list):
// tags balance and nest, attribute values are quoted, text has no raw '<', entities are the
// five predefined ones. Returns "" when well formed, else the problem and its offset.
#pragma once

#include <string>
#include <vector>

namespace trillium::sweep::test {

inline std::string xml_problem(const std::string& s) {
  std::vector<std::string> stack;
  size_t i = 0;
  bool root_seen = false;
  auto at = [&](const std::string& what) { return what + " at offset " + std::to_string(i); };
  while (i < s.size()) {
    if (s[i] == '<') {
      if (s.compare(i, 5, "<?xml") == 0) {
        const size_t e = s.find("?>", i);
        if (e == std::string::npos) return at("unterminated declaration");
        i = e + 2;
        continue;
      }
      const bool closing = i + 1 < s.size() && s[i + 1] == '/';
      size_t j = i + (closing ? 2 : 1);
      const size_t name_start = j;
      while (j < s.size() && (std::isalnum((unsigned char)s[j]) || s[j] == '-' || s[j] == ':')) ++j;
      const std::string name = s.substr(name_start, j - name_start);
      if (name.empty()) return at("empty tag name");
      bool self_closing = false;
      while (j < s.size() && s[j] != '>') {
        if (s[j] == '"') {
          const size_t e = s.find('"', j + 1);
          if (e == std::string::npos) return at("unterminated attribute");
          if (s.substr(j + 1, e - j - 1).find('<') != std::string::npos)
            return at("'<' in attribute");
          j = e + 1;
          continue;
        }
        if (s[j] == '/' && j + 1 < s.size() && s[j + 1] == '>') self_closing = true;
        ++j;
      }
      if (j >= s.size()) return at("unterminated tag");
      if (closing) {
        if (stack.empty() || stack.back() != name) return at("mismatched </" + name + ">");
        stack.pop_back();
      } else if (!self_closing) {
        if (stack.empty() && root_seen) return at("second root element");
        root_seen = true;
        stack.push_back(name);
      }
      i = j + 1;
    } else if (s[i] == '&') {
      const size_t e = s.find(';', i);
      const std::string ent = e == std::string::npos ? "" : s.substr(i, e - i + 1);
      if (ent != "&lt;" && ent != "&gt;" && ent != "&amp;" && ent != "&quot;" && ent != "&apos;")
        return at("bad entity");
      i = e + 1;
    } else {
      ++i;
    }
  }
  if (!stack.empty()) return "unclosed <" + stack.back() + ">";
  if (!root_seen) return "no root element";
  return "";
}

}  // namespace trillium::sweep::test
