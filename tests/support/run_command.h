// Runs a shell command from a test and captures its output (header-only, for the tests that
// drive the built tools as programs).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace trillium::testing {

struct CommandResult {
  int status = -1;  // the exit status, -1 when the command could not run or was killed
  std::string out;
};

// Captures stdout, and stderr too when merge_stderr (else stderr is discarded).
inline CommandResult run_command(const std::string& cmd, bool merge_stderr = true) {
  CommandResult r;
  FILE* p = popen((cmd + (merge_stderr ? " 2>&1" : " 2>/dev/null")).c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int s = pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

}  // namespace trillium::testing
