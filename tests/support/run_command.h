// Runs a shell command from a test and captures its output (header-only, for the tests that
// drive the built tools as programs).
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace trillium::testing {

struct CommandResult {
  int status = -1;   // the exit status, -1 when the command could not run or was killed
  bool ran = false;  // the shell started (popen succeeded)
  std::string out;
};

// Where the command's stderr goes: into `out` after stdout, nowhere, or the test's own stderr
// (for a command that redirects it itself).
enum class Stderr { kMerge, kDiscard, kInherit };

// Captures the command's stdout (and its stderr as `err` says).
inline CommandResult run_command(const std::string& cmd, Stderr err) {
  CommandResult r;
  const char* redirect = err == Stderr::kMerge     ? " 2>&1"
                         : err == Stderr::kDiscard ? " 2>/dev/null"
                                                   : "";
  FILE* p = popen((cmd + redirect).c_str(), "r");
  if (!p) return r;
  r.ran = true;
  std::array<char, 4096> buf;
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int s = pclose(p);
  r.status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
  return r;
}

// Captures stdout, and stderr too when merge_stderr (else stderr is discarded).
inline CommandResult run_command(const std::string& cmd, bool merge_stderr = true) {
  return run_command(cmd, merge_stderr ? Stderr::kMerge : Stderr::kDiscard);
}

}  // namespace trillium::testing
