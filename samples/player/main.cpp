// trillium-player OBJECT.glb --light LIGHT.glb [--light ...] [--scene SCENE.json] [--headless ...]:
// the sample player of the lean runtime (samples/player/player.h).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "samples/player/player.h"

int main(int argc, char** argv) {
  CLI::App app{
      "trillium-player: relight a baked object under light archives (window or --headless)"};
  trillium::player::PlayerArgs args;
  trillium::player::add_flags(app, args);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return args.headless ? (args.cpu ? trillium::player::run_headless_cpu(args)
                                     : trillium::player::run_headless(args))
                         : trillium::player::run_window(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trillium-player: error: %s\n", e.what());
    return 1;
  }
}
