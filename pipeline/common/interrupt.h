// Ctrl-C and kill (SIGINT, SIGTERM) during a long step: the handler only sets a flag; the step
// checks it at safe points and throws Interrupted, so the stack unwinds, temporary files are
// removed (format's AtomicFile) and no partial output is left. A second signal exits at once
// (the atomic writes still leave no partial file under the target name).
#pragma once

#include <stdexcept>

namespace trillium::pipeline {

class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted (no output written)") {}
};

// Installs the handlers (idempotent).
void install_interrupt_handlers();
bool interrupt_requested();
// Throws Interrupted if a signal arrived.
void check_interrupt();

}  // namespace trillium::pipeline
