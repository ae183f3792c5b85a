// The two faces of trillium-player: a GLFW window with an ImGui panel (window.cpp) and the same
// renderer headless through EGL (headless.cpp). Both load the archives the same way and draw
// through the embedding API (runtime/embed/trillium_view.h) on contexts they create.
#pragma once

#include "runtime/embed/trillium_view.h"
#include "runtime/scene/resident_scene.h"
#include "samples/player/player_options.h"

namespace trillium::player {

// Loads the object (its first --resident-bands bands; the rest stream) and every light.
runtime::ResidentScene load_session(const PlayerArgs& args, const ResolvedSettings& settings);
// The embedding API's options of --shading and --no-stream.
embed::ViewOptions view_options(const PlayerArgs& args);

int run_headless(const PlayerArgs& args);
// --headless --cpu: the same frames from cpu::CpuEvaluator, wall-clock timed (headless_cpu.cpp).
int run_headless_cpu(const PlayerArgs& args);
int run_window(const PlayerArgs& args);

}  // namespace trillium::player
