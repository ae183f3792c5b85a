// The built command-line tools, for tests that run them end to end (bake, light, player,
// reference). Header-only; TRILLIUM_BINARY_DIR is the build tree (tests/CMakeLists.txt).
#pragma once

#include <string>

#include <gtest/gtest.h>

#include "tests/support/run_command.h"

namespace trillium::testing {

// <build>/bin/<name>.
inline std::string tool(const std::string& name) {
  return std::string(TRILLIUM_BINARY_DIR) + "/bin/" + name;
}

// Runs `cmd` (stderr merged) and fails the test, with the command and its output, unless it
// exits 0.
inline void run_ok(const std::string& cmd) {
  const CommandResult r = run_command(cmd);
  ASSERT_EQ(r.status, 0) << cmd << "\n" << r.out;
}

}  // namespace trillium::testing
