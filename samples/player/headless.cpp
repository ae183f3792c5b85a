// trillium-player --headless: the window's renderer through EGL, timed over --frames frames,
// drawn through the embedding API (runtime/embed/trillium_view.h) into a target of its own.
//
// Timings: load (archives read and decoded), first frame (renderer construction, the resident
// bands uploaded and the first frame finished on the GPU), upload (construction until every band
// is resident), and per frame the GPU time of each pass from timer queries; FPS = 1000 / median
// GPU frame time (what the GPU sustains; a window adds presentation).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "format/image/image.h"
#include "format/image/tonemap.h"
#include "format/statistics/median.h"
#include "runtime/embed/trillium_view.h"
#include "runtime/gl/context.h"
#include "runtime/gl/readback.h"
#include "runtime/render/renderer.h"
#include "samples/player/frame_output.h"
#include "samples/player/orbit_camera.h"
#include "samples/player/player.h"

namespace trillium::player {
namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The player's own target: linear RGBA32F colour with a depth buffer, cleared each frame, that
// the embedding API composites into (its colour is then the renderer's image exactly).
class HeadlessTarget {
 public:
  explicit HeadlessTarget(const runtime::ImageSpec& image)
      : framebuffer_(image.width, image.height, GL_RGBA32F, true) {}
  embed::Target clear() const {
    const GLfloat zero[4] = {0, 0, 0, 0}, far = 1.0f;
    glClearNamedFramebufferfv(framebuffer_.id(), GL_COLOR, 0, zero);
    glClearNamedFramebufferfv(framebuffer_.id(), GL_DEPTH, 0, &far);
    return embed::Target{framebuffer_.id(), 0, 0, framebuffer_.width(), framebuffer_.height()};
  }
  image::Image read() const { return gl::read_framebuffer(framebuffer_, 4); }

 private:
  gl::Framebuffer framebuffer_;
};

}  // namespace

runtime::ResidentScene load_session(const PlayerArgs& a, const ResolvedSettings& s) {
  return runtime::load_resident_scene(a.object, a.lights, s.scene_options,
                                      std::max(a.resident_bands, 0));
}

embed::ViewOptions view_options(const PlayerArgs& a) {
  embed::ViewOptions vo;
  vo.compute_shading = a.shading == "compute";
  vo.stream = !a.no_stream;
  return vo;
}

int run_headless(const PlayerArgs& a) {
  const auto t_load = Clock::now();
  ResolvedSettings s = resolve_settings(a);
  std::unique_ptr<gl::Context> context = gl::create_headless_context();
  runtime::ResidentScene loaded = load_session(a, s);
  finish_settings(a, loaded, s);
  const double load_ms = ms_since(t_load);
  if (!a.quiet && !a.json) {
    fmt::print(stderr, "trillium-player: {}\n  {} triangles, level {}, {} light archive(s); {}\n",
               context->info().summary(), loaded.triangles.size(), loaded.level,
               loaded.lights.size(), runtime::describe(s.shading));
  }
  const auto t_start = Clock::now();
  embed::View view(std::move(loaded), view_options(a));
  const runtime::ResidentScene& scene = view.scene();
  render::Renderer& r = view.renderer();
  const embed::Camera camera = embed_camera(s.image.camera, view.near_plane());
  const embed::FrameSettings settings{s.shading, s.image.ssaa, embed::Output::kLinear};
  const HeadlessTarget target(s.image);
  auto draw = [&] { view.draw(camera, target.clear(), settings); };
  draw();
  glFinish();
  const double first_frame_ms = ms_since(t_start);
  const int first_frame_bands = r.frame_bands();
  double upload_ms = r.streaming_done() ? first_frame_ms : -1.0;
  std::vector<render::FrameTimes> times;
  std::vector<double> cpu_ms;
  auto collect = [&](bool wait) {
    while (auto t = wait ? r.wait_times() : r.poll_times()) times.push_back(*t);
  };
  for (int f = 1; f < a.frames; ++f) {
    const auto t0 = Clock::now();
    draw();
    cpu_ms.push_back(ms_since(t0));
    if (upload_ms < 0 && r.streaming_done()) upload_ms = ms_since(t_start);
    collect(false);
  }
  collect(true);
  // Every timed frame ran inside this span: their GPU times cannot add up to more.
  const double frames_wall_ms = ms_since(t_start);
  if (!r.streaming_done()) {
    r.finish_uploads();
    upload_ms = ms_since(t_start);
  }
  // The frames after the first measure steady state; the first includes the shader compile.
  std::vector<double> gpu_total;
  for (size_t i = times.size() > 1 ? 1 : 0; i < times.size(); ++i)
    gpu_total.push_back(times[i].total_ms());
  const double gpu_median = statistics::median(gpu_total).value_or(0.0);
  std::string preview;  // the PNG beside an EXR --out
  if (!a.out.empty()) {
    // The image of the last frame (fully refined once streaming is done).
    draw();
    const image::Image img = target.read();
    const std::filesystem::path out(a.out);
    preview = write_frame(out, img, s.shading, s.image.ssaa, "trillium-player");
  }
  runtime::MemoryReport mem = scene.cpu_memory();
  mem.merge(r.gpu_memory());
  if (a.json) {
    nlohmann::json frames = nlohmann::json::array();
    for (const render::FrameTimes& t : times) {
      frames.push_back({{"ids_ms", t.ids_ms},
                        {"shade_ms", t.shade_ms},
                        {"resolve_ms", t.resolve_ms},
                        {"total_ms", t.total_ms()}});
    }
    const nlohmann::json report = {
        {"device", context->info().summary()},
        {"software_renderer", context->info().software},
        {"object", a.object},
        {"lights", a.lights},
        {"mode", std::string(runtime::shading_mode_name(s.shading.mode))},
        {"settings", runtime::describe(s.shading)},
        {"paper_level", s.shading.paper_level},
        {"shading_pass", a.shading},
        {"width", s.image.width},
        {"height", s.image.height},
        {"ssaa", s.image.ssaa},
        {"level", scene.level},
        {"triangles", scene.triangles.size()},
        {"frames", frames},
        {"gpu_ms_median", gpu_median},
        {"gpu_ms_min",
         gpu_total.empty() ? 0.0 : *std::min_element(gpu_total.begin(), gpu_total.end())},
        {"fps", gpu_median > 0 ? 1000.0 / gpu_median : 0.0},
        {"cpu_submit_ms_median", statistics::median(cpu_ms).value_or(0.0)},
        {"load_ms", load_ms},
        {"first_frame_ms", first_frame_ms},
        {"frames_wall_ms", frames_wall_ms},
        {"first_frame_bands", first_frame_bands},
        {"upload_ms", upload_ms},
        {"bands", r.total_bands()},
        {"upload_bytes", r.upload_stats().bytes},
        {"memory", mem.to_json()},
        {"out", a.out},
        {"preview", preview}};
    std::printf("%s\n", report.dump(2).c_str());
  } else if (!a.quiet) {
    fmt::print(stderr,
               "  first frame {:.1f} ms ({} of {} bands), all bands resident after {:.1f} ms\n",
               first_frame_ms, first_frame_bands, r.total_bands(), upload_ms);
    fmt::print(stderr, "  {} frames: GPU {:.3f} ms median ({:.1f} FPS)\n", times.size(), gpu_median,
               gpu_median > 0 ? 1000.0 / gpu_median : 0.0);
    fmt::print(stderr, "{}", mem.table());
    if (!a.out.empty())
      fmt::print(stderr, "  wrote {}{}\n", a.out, preview.empty() ? "" : " and " + preview);
  }
  return 0;
}

}  // namespace trillium::player
