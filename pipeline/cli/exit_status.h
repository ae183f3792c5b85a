// A command that must end with a particular exit status (e.g. `compare --fail` exceeding its
// threshold) throws ExitStatus after printing its report; main() returns the code.
#pragma once

namespace trillium::cli {

struct ExitStatus {
  int code = 0;
};

}  // namespace trillium::cli
