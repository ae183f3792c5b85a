#include "runtime/gl/shader_library.h"

#include <algorithm>
#include <cctype>
#include <regex>
#include <set>
#include <sstream>

#include "runtime/gl/error.h"

namespace trillium::gl {
namespace {

std::string_view trim_left(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

std::string_view trim(std::string_view s) {
  s = trim_left(s);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// The directive word of a preprocessor line ("include", "version"), or empty.
std::string_view directive(std::string_view line) {
  line = trim_left(line);
  if (line.empty() || line.front() != '#') return {};
  line = trim_left(line.substr(1));
  size_t n = 0;
  while (n < line.size() && std::isalpha(static_cast<unsigned char>(line[n]))) ++n;
  return line.substr(0, n);
}

bool is_system_include(std::string_view line) {
  line = trim_left(line);
  line = trim_left(line.substr(1));  // '#'
  line = trim_left(line.substr(7));  // "include"
  return !line.empty() && line.front() == '<';
}

// The quoted name of an #include line; throws when the line is malformed.
std::string include_name(std::string_view line, const std::string& where) {
  line = trim_left(line);
  line = trim_left(line.substr(1));  // '#'
  line = trim_left(line.substr(7));  // "include"
  if (line.empty() || line.front() != '"') {
    throw GlError(where + ": malformed #include (expected #include \"file\")");
  }
  const size_t close = line.find('"', 1);
  if (close == std::string_view::npos) throw GlError(where + ": unterminated #include name");
  std::string name(line.substr(1, close - 1));
  std::string_view rest = trim(line.substr(close + 1));
  if (!rest.empty() && rest.substr(0, 2) != "//") {
    throw GlError(where + ": unexpected text after #include \"" + name + "\"");
  }
  return name;
}

std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) {
      if (pos < text.size()) lines.push_back(text.substr(pos));
      break;
    }
    lines.push_back(text.substr(pos, end - pos));
    pos = end + 1;
  }
  return lines;
}

class Expander {
 public:
  Expander(const ShaderLibrary& lib, ExpandedSource& out) : lib_(lib), out_(out) {}

  void emit(std::string_view text, int file, int line) {
    out_.text.append(text);
    out_.text.push_back('\n');
    out_.lines.push_back({file, line});
  }

  int file_index(const std::string& name) {
    auto it = std::find(out_.files.begin(), out_.files.end(), name);
    if (it != out_.files.end()) return static_cast<int>(it - out_.files.begin());
    out_.files.push_back(name);
    return static_cast<int>(out_.files.size() - 1);
  }

  // Expands `name`; `skip_version` drops the main file's #version line (already emitted).
  void expand(const std::string& name, int skip_version_line) {
    if (done_.count(name)) return;
    done_.insert(name);
    stack_.push_back(name);
    const int fi = file_index(name);
    const auto lines = split_lines(lib_.source(name));
    for (size_t k = 0; k < lines.size(); ++k) {
      const int line_no = static_cast<int>(k) + 1;
      const std::string where = name + ":" + std::to_string(line_no);
      const std::string_view d = directive(lines[k]);
      if (d == "version") {
        if (line_no == skip_version_line) continue;
        throw GlError(where + ": #version is only allowed as the first line of the main file");
      }
      if (d == "include" && is_system_include(lines[k])) {
        // `#include <...>` belongs to the C++ side of a shared header (inside #ifdef
        // __cplusplus): left for the GLSL preprocessor, which skips it.
        emit(lines[k], fi, line_no);
        continue;
      }
      if (d == "include") {
        const std::string inc = include_name(lines[k], where);
        if (std::find(stack_.begin(), stack_.end(), inc) != stack_.end()) {
          throw GlError(where + ": #include \"" + inc + "\" forms a cycle");
        }
        if (!lib_.contains(inc)) {
          std::string known;
          for (const std::string& n : lib_.names()) known += (known.empty() ? "" : ", ") + n;
          throw GlError(where + ": cannot include \"" + inc +
                        "\": no such shader file (known: " + known + ")");
        }
        expand(inc, 0);
        continue;
      }
      emit(lines[k], fi, line_no);
    }
    stack_.pop_back();
  }

 private:
  const ShaderLibrary& lib_;
  ExpandedSource& out_;
  std::set<std::string> done_;
  std::vector<std::string> stack_;
};

}  // namespace

const ShaderLibrary& ShaderLibrary::builtin() {
  static const ShaderLibrary lib = [] {
    ShaderLibrary l;
    l.add(builtin_shader_files());
    return l;
  }();
  return lib;
}

void ShaderLibrary::add(std::string name, std::string text) {
  files_[std::move(name)] = std::move(text);
}

void ShaderLibrary::add(std::span<const ShaderFile> files) {
  for (const ShaderFile& f : files) add(std::string(f.name), std::string(f.text));
}

bool ShaderLibrary::contains(std::string_view name) const {
  return files_.find(name) != files_.end();
}

const std::string& ShaderLibrary::source(std::string_view name) const {
  auto it = files_.find(name);
  if (it == files_.end()) {
    std::string known;
    for (const auto& [n, _] : files_) known += (known.empty() ? "" : ", ") + n;
    throw GlError("no shader file \"" + std::string(name) + "\" (known: " + known + ")");
  }
  return it->second;
}

std::vector<std::string> ShaderLibrary::names() const {
  std::vector<std::string> n;
  for (const auto& [name, _] : files_) n.push_back(name);
  return n;
}

ExpandedSource ShaderLibrary::expand(std::string_view main, std::span<const Define> defines) const {
  ExpandedSource out;
  out.main = std::string(main);
  Expander ex(*this, out);
  const int main_index = ex.file_index(out.main);
  const int defines_index = ex.file_index("<defines>");
  // The #version line: the main file's first line that is not blank or a // comment.
  const auto lines = split_lines(source(main));
  int version_line = 0;
  for (size_t k = 0; k < lines.size(); ++k) {
    const std::string_view t = trim(lines[k]);
    if (t.empty() || t.substr(0, 2) == "//") continue;
    if (directive(t) == "version") version_line = static_cast<int>(k) + 1;
    break;
  }
  if (version_line > 0) {
    ex.emit(lines[version_line - 1], main_index, version_line);
  } else {
    ex.emit("#version 450 core", defines_index, 0);
  }
  for (const Define& d : defines) {
    ex.emit("#define " + d.name + (d.value.empty() ? "" : " " + d.value), defines_index, 0);
  }
  ex.expand(out.main, version_line);
  return out;
}

std::string ExpandedSource::location(int n) const {
  if (n < 1 || n > static_cast<int>(lines.size())) return main + ":?";
  const Line& l = lines[static_cast<size_t>(n - 1)];
  return files[static_cast<size_t>(l.file)] + ":" + std::to_string(l.line);
}

std::string ExpandedSource::translate_log(std::string_view log) const {
  // Mesa "0:12(5): error: ...", NVIDIA "0(12) : error C1008: ...", others "ERROR: 0:12: ...".
  static const std::regex mesa(R"(^\s*\d+:(\d+)\(\d+\):\s*(.*)$)");
  static const std::regex nvidia(R"(^\s*\d+\((\d+)\)\s*:\s*(.*)$)");
  static const std::regex generic(R"(^\s*((?:ERROR|WARNING):)\s*\d+:(\d+):\s*(.*)$)");
  std::ostringstream out;
  bool first = true;
  for (std::string_view raw : split_lines(log)) {
    const std::string line(trim(raw));
    if (line.empty()) continue;
    std::smatch m;
    std::string mapped;
    if (std::regex_match(line, m, mesa) || std::regex_match(line, m, nvidia)) {
      mapped = location(std::stoi(m[1].str())) + ": " + m[2].str();
    } else if (std::regex_match(line, m, generic)) {
      std::string kind = m[1].str();
      std::transform(kind.begin(), kind.end(), kind.begin(),
                     [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
      mapped = location(std::stoi(m[2].str())) + ": " + kind + " " + m[3].str();  // "error: ..."
    } else {
      mapped = line;
    }
    if (!first) out << '\n';
    out << mapped;
    first = false;
  }
  return out.str();
}

}  // namespace trillium::gl
