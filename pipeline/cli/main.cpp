// trillium: the asset build step and its measurement tools, one sub-command each.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "commands.h"
#include "pipeline/cli/exit_status.h"

int main(int argc, char** argv) {
  CLI::App app{"trillium: all-frequency relighting in local frame: bake, light, reference, compare"};
  app.require_subcommand(1);
  trillium::cli::register_all(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const trillium::cli::ExitStatus& s) {
    return s.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trillium: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
