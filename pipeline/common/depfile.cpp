#include "pipeline/common/depfile.h"

#include <stdexcept>

#include "format/io/atomic_file.h"

namespace trillium::pipeline {
namespace {

std::string escaped(const std::filesystem::path& p) {
  const std::string s = p.generic_string();
  std::string out;
  for (char c : s) {
    if (c == '\n' || c == '\r')
      throw std::invalid_argument("depfile: the path '" + s + "' holds a line break");
    if (c == ' ' || c == '#') out += '\\';
    if (c == '$') out += '$';
    out += c;
  }
  return out;
}

}  // namespace

std::string depfile_rule(const std::filesystem::path& target,
                         const std::vector<std::filesystem::path>& inputs) {
  std::string rule = escaped(target) + ":";
  for (const std::filesystem::path& in : inputs) rule += " \\\n  " + escaped(in);
  return rule + "\n";
}

void write_depfile(const std::filesystem::path& depfile, const std::filesystem::path& target,
                   const std::vector<std::filesystem::path>& inputs) {
  format::write_file_atomically(depfile, depfile_rule(target, inputs));
}

}  // namespace trillium::pipeline
