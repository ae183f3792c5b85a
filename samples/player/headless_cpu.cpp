// trillium-player --headless --cpu: the frames of --headless computed by cpu::CpuEvaluator (the
// GL renderer's image on the CPU, same arithmetic), so a machine without a usable GPU, or a
// sweep comparing CPU and GPU cost, gets the same image and a frame time.
//
// Timing: wall-clock ms of each CpuEvaluator::render call (id pass, shading, resolve; every
// hardware thread through TBB). The evaluator makes every band resident before the first frame,
// so there is no streaming: load_ms covers reading, decoding and that upload.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "format/image/tonemap.h"
#include "format/statistics/median.h"
#include "runtime/cpu/evaluator.h"
#include "samples/player/frame_output.h"
#include "samples/player/player.h"

namespace trillium::player {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

}  // namespace

int run_headless_cpu(const PlayerArgs& a) {
  const auto t_load = Clock::now();
  ResolvedSettings s = resolve_settings(a);
  runtime::ResidentScene scene = load_session(a, s);
  finish_settings(a, scene, s);
  const cpu::CpuEvaluator evaluator(scene);
  const double load_ms = ms_since(t_load);
  if (!a.quiet && !a.json) {
    fmt::print(stderr, "trillium-player: CPU evaluator\n  {} triangles, level {}; {}\n",
               scene.triangles.size(), scene.level, runtime::describe(s.shading));
  }
  std::vector<double> frame_ms;
  image::Image img;
  for (int f = 0; f < a.frames; ++f) {
    const auto t0 = Clock::now();
    img = evaluator.render(s.shading, s.image);
    frame_ms.push_back(ms_since(t0));
  }
  // As on the GPU, the first frame is left out of the median when there are others (it pays
  // for first-touch allocation and cold caches).
  std::vector<double> steady(frame_ms.begin() + (frame_ms.size() > 1 ? 1 : 0), frame_ms.end());
  const double med = statistics::median(steady).value_or(0.0);
  std::string preview;  // the PNG beside an EXR --out
  if (!a.out.empty()) {
    const std::filesystem::path out(a.out);
    preview = write_frame(out, img, s.shading, s.image.ssaa, "trillium-player --cpu");
  }
  if (a.json) {
    const nlohmann::json report = {
        {"device", "cpu"},
        {"evaluator", "cpu::CpuEvaluator"},
        {"object", a.object},
        {"lights", a.lights},
        {"mode", std::string(runtime::shading_mode_name(s.shading.mode))},
        {"settings", runtime::describe(s.shading)},
        {"paper_level", s.shading.paper_level},
        {"width", s.image.width},
        {"height", s.image.height},
        {"ssaa", s.image.ssaa},
        {"level", scene.level},
        {"triangles", scene.triangles.size()},
        {"frame_ms", frame_ms},
        {"cpu_ms_median", med},
        {"cpu_ms_min", steady.empty() ? 0.0 : *std::min_element(steady.begin(), steady.end())},
        {"fps", med > 0 ? 1000.0 / med : 0.0},
        {"load_ms", load_ms},
        {"out", a.out},
        {"preview", preview}};
    std::printf("%s\n", report.dump(2).c_str());
  } else if (!a.quiet) {
    fmt::print(stderr, "  {} frames: CPU {:.3f} ms median ({:.1f} FPS)\n", frame_ms.size(), med,
               med > 0 ? 1000.0 / med : 0.0);
    if (!a.out.empty())
      fmt::print(stderr, "  wrote {}{}\n", a.out, preview.empty() ? "" : " and " + preview);
  }
  return 0;
}

}  // namespace trillium::player
