// Depfiles for build systems: the Make rule Ninja (`depfile = ...`, `deps = gcc`) and Make read to
// learn which files a step read, so editing any of them re-runs the step and nothing else does.
//
//   target: input1 input2 ...
//
// One rule, written atomically (a build interrupted mid-write never sees half a rule). Paths are
// escaped as GCC's -MD writes them: a space or '#' gets a backslash, '$' is doubled; a newline in
// a path cannot be expressed and is refused.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace trillium::pipeline {

// The rule's text. Throws std::invalid_argument for a path holding a newline.
std::string depfile_rule(const std::filesystem::path& target,
                         const std::vector<std::filesystem::path>& inputs);

// Writes depfile_rule(target, inputs) to `depfile` atomically. Throws std::runtime_error naming
// the file on an I/O error.
void write_depfile(const std::filesystem::path& depfile, const std::filesystem::path& target,
                   const std::vector<std::filesystem::path>& inputs);

}  // namespace trillium::pipeline
