// Running the sibling tools: posix_spawn of a program with its stdout captured (the --json
// report) and its stderr sent to a log file, timed by wall clock.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace trillium::sweep {

struct ProcessResult {
  int exit_code = -1;    // the exit status, or 128 + signal when killed by one
  std::string out;       // stdout
  double seconds = 0.0;  // wall time from spawn to exit
};

// argv[0] is the program's path. stderr is appended to `log` (created if needed; /dev/null when
// empty). Throws std::runtime_error when the program cannot be started.
ProcessResult run_process(const std::vector<std::string>& argv, const std::filesystem::path& log);

// The folder of the running executable (/proc/self/exe's), where the sibling tools are.
std::filesystem::path executable_dir();

// "prog arg arg ..." with shell quoting where needed, for messages and logs.
std::string command_line(const std::vector<std::string>& argv);

}  // namespace trillium::sweep
