// trillium-player's window: GLFW + Dear ImGui over the GL renderer, drawn through the embedding
// API (runtime/embed/trillium_view.h) into the window's framebuffer, display-encoded.
//
// Mouse: left drag orbits, middle drag (or shift + left) pans, wheel zooms, right drag rotates
// the environment. Keys: 1 / 2 / 3 paper / wavelet-lookup / wavelet-table, L next light
// archive, [ / ] fewer / more bands, T next tone mapper, - / = exposure, P screenshot (PNG of
// the window, panel included), H hide the panel, Esc quit. The panel shows the GPU time of each
// pass (timer queries, smoothed), the bands resident while they stream, and the memory per part.
#include "runtime/gl/gl.h"  // before GLFW, which would include the legacy GL header
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include <fmt/core.h>

#include "format/image/image.h"
#include "runtime/embed/trillium_view.h"
#include "runtime/gl/context.h"
#include "runtime/gl/readback.h"
#include "runtime/render/renderer.h"
#include "samples/player/orbit_camera.h"
#include "samples/player/player.h"

namespace trillium::player {
namespace {

struct Input {
  double scroll = 0.0;
};

void on_scroll(GLFWwindow* w, double, double dy) {
  if (ImGui::GetIO().WantCaptureMouse) return;
  static_cast<Input*>(glfwGetWindowUserPointer(w))->scroll += dy;
}

std::string screenshot(const std::string& dir, int width, int height, int index) {
  const image::Image img = gl::read_framebuffer(0, width, height, 3);
  std::filesystem::create_directories(dir);
  const std::string path =
      (std::filesystem::path(dir) / fmt::format("trillium-player-{:03}.png", index)).string();
  image::write_png(path, img,
                   {{"software", "trillium-player"}, {"content", "window (display-encoded sRGB)"}});
  return path;
}

// The panel's settings: everything a user picks at run time (runtime/scene/shading_options.h).
void draw_settings(const runtime::ResidentScene& scene, runtime::ShadingOptions& o, int& ssaa) {
  const char* mappers[] = {"linear", "pbr-neutral", "aces"};
  if (scene.lights.size() > 1) ImGui::SliderInt("light", &o.light, 0, int(scene.lights.size()) - 1);
  int paper = o.paper_level;
  if (ImGui::SliderInt("paper level", &paper, 1, 2)) o.paper_level = paper;
  bool interp = o.table_lookup == runtime::TableLookup::kInterpolate;
  if (ImGui::Checkbox("interpolate table", &interp))
    o.table_lookup = interp ? runtime::TableLookup::kInterpolate : runtime::TableLookup::kNearest;
  bool bilinear = o.texel_filter == runtime::TexelFilter::kBilinear;
  if (ImGui::Checkbox("bilinear texels", &bilinear))
    o.texel_filter = bilinear ? runtime::TexelFilter::kBilinear : runtime::TexelFilter::kNearest;
  ImGui::Checkbox("normal maps", &o.normal_maps);
  ImGui::SliderInt("bands", &o.band_limit, 1, 8);
  ImGui::SliderInt("node cap", &o.node_cap, 0, 512);
  float rot = float(o.env_rotation_deg), inten = float(o.intensity), expo = float(o.exposure_stops);
  if (ImGui::SliderFloat("env rotation", &rot, -360.0f, 360.0f)) o.env_rotation_deg = rot;
  if (ImGui::SliderFloat("intensity", &inten, 0.0f, 8.0f)) o.intensity = inten;
  if (ImGui::SliderFloat("exposure", &expo, -8.0f, 8.0f)) o.exposure_stops = expo;
  int mapper = int(o.tone_mapper);
  if (ImGui::Combo("tone mapper", &mapper, mappers, 3)) o.tone_mapper = image::ToneMapper(mapper);
  ImGui::SliderInt("ssaa", &ssaa, 1, 4);
}

}  // namespace

int run_window(const PlayerArgs& a) {
  ResolvedSettings s = resolve_settings(a);
  gl::WindowOptions wo;
  wo.width = s.image.width;
  wo.height = s.image.height;
  wo.title = "trillium-player: " + a.object;
  auto window = gl::create_window_context(wo);
  runtime::ResidentScene loaded = load_session(a, s);
  finish_settings(a, loaded, s);
  embed::View view(std::move(loaded), view_options(a));
  const runtime::ResidentScene& scene = view.scene();
  render::Renderer& renderer = view.renderer();
  OrbitCamera camera(s.image.camera);
  runtime::ShadingOptions o = s.shading, last_good = s.shading;

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui_ImplGlfw_InitForOpenGL(window->window(), true);
  ImGui_ImplOpenGL3_Init("#version 450");
  Input input;
  glfwSetWindowUserPointer(window->window(), &input);
  glfwSetScrollCallback(window->window(), on_scroll);

  double last_x = 0, last_y = 0;
  glfwGetCursorPos(window->window(), &last_x, &last_y);
  render::FrameTimes smoothed;
  bool show_panel = true;
  int frame = 0, shots = 0;
  std::string last_shot, error;
  const char* modes[] = {"paper", "wavelet-lookup", "wavelet-table"};
  while (!window->should_close()) {
    glfwPollEvents();
    GLFWwindow* w = window->window();
    const ImGuiIO& io = ImGui::GetIO();
    double x = 0, y = 0;
    glfwGetCursorPos(w, &x, &y);
    const double dx = x - last_x, dy = y - last_y;
    last_x = x, last_y = y;
    if (!io.WantCaptureMouse) {
      const bool shift = glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS;
      if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS && !shift)
        camera.orbit(-dx * 0.01, dy * 0.01);
      if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS ||
          (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS && shift)) {
        camera.pan(-dx * 0.002, dy * 0.002);
      }
      if (glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS)
        o.env_rotation_deg += dx * 0.5;
      if (input.scroll != 0.0) camera.zoom(input.scroll);
    }
    input.scroll = 0.0;
    bool take_shot = false;
    if (!io.WantCaptureKeyboard) {
      static bool down[512] = {};
      auto pressed = [&](int key) {
        const bool now = glfwGetKey(w, key) == GLFW_PRESS;
        const bool edge = now && !down[key];
        down[key] = now;
        return edge;
      };
      if (pressed(GLFW_KEY_ESCAPE)) glfwSetWindowShouldClose(w, GLFW_TRUE);
      if (pressed(GLFW_KEY_1)) o.mode = runtime::ShadingMode::kPaper;
      if (pressed(GLFW_KEY_2)) o.mode = runtime::ShadingMode::kWaveletLookup;
      if (pressed(GLFW_KEY_3)) o.mode = runtime::ShadingMode::kWaveletTable;
      if (pressed(GLFW_KEY_L)) o.light = (o.light + 1) % int(scene.lights.size());
      if (pressed(GLFW_KEY_LEFT_BRACKET)) o.band_limit = std::max(1, o.band_limit - 1);
      if (pressed(GLFW_KEY_RIGHT_BRACKET)) o.band_limit = std::min(8, o.band_limit + 1);
      if (pressed(GLFW_KEY_T)) o.tone_mapper = image::ToneMapper((int(o.tone_mapper) + 1) % 3);
      if (pressed(GLFW_KEY_MINUS)) o.exposure_stops -= 0.5;
      if (pressed(GLFW_KEY_EQUAL)) o.exposure_stops += 0.5;
      if (pressed(GLFW_KEY_H)) show_panel = !show_panel;
      if (pressed(GLFW_KEY_P)) take_shot = true;
    }
    int fw = 0, fh = 0;
    window->framebuffer_size(&fw, &fh);
    if (fw < 1 || fh < 1) continue;
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, fw, fh);
    glClearColor(0, 0, 0, 1);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const embed::Camera cam = embed_camera(camera.spec(), view.near_plane());
    const embed::Target target{0, 0, 0, fw, fh};
    try {
      view.draw(cam, target, {o, s.image.ssaa, embed::Output::kDisplay});
      last_good = o;
      error.clear();
    } catch (const runtime::ResidentSceneError& e) {
      // E.g. a mode the light cannot serve: the last settings that could.
      error = e.what();
      view.draw(cam, target, {last_good, s.image.ssaa, embed::Output::kDisplay});
    }
    while (auto t = renderer.poll_times()) {
      const double k = frame < 3 ? 1.0 : 0.1;
      smoothed.ids_ms += k * (t->ids_ms - smoothed.ids_ms);
      smoothed.shade_ms += k * (t->shade_ms - smoothed.shade_ms);
      smoothed.resolve_ms += k * (t->resolve_ms - smoothed.resolve_ms);
    }

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    if (show_panel) {
      ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
      ImGui::SetNextWindowBgAlpha(0.75f);
      ImGui::Begin("Trillium", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
      ImGui::Text("GPU %.3f ms (ids %.3f, shade %.3f, resolve %.3f)", smoothed.total_ms(),
                  smoothed.ids_ms, smoothed.shade_ms, smoothed.resolve_ms);
      ImGui::Text("%.0f FPS (GPU), %d x %d x %d^2 samples",
                  smoothed.total_ms() > 0 ? 1000.0 / smoothed.total_ms() : 0.0, fw, fh,
                  s.image.ssaa);
      ImGui::Text("bands resident %d / %d", renderer.resident_bands(), renderer.total_bands());
      int mode = int(o.mode);
      if (ImGui::Combo("mode", &mode, modes, 3)) o.mode = runtime::ShadingMode(mode);
      if (ImGui::CollapsingHeader("settings")) draw_settings(scene, o, s.image.ssaa);
      if (ImGui::Button("screenshot (P)")) take_shot = true;
      if (!last_shot.empty()) ImGui::Text("saved %s", last_shot.c_str());
      if (!error.empty()) ImGui::TextWrapped("%s", error.c_str());
      ImGui::End();
    }
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    ++frame;
    if (a.screenshot_after > 0 && frame == a.screenshot_after) take_shot = true;
    if (take_shot) {
      last_shot = screenshot(a.screenshot_dir, fw, fh, shots++);
      if (!a.quiet) fmt::print(stderr, "trillium-player: wrote {}\n", last_shot);
    }
    window->swap_buffers();
    if ((a.screenshot_after > 0 && frame >= a.screenshot_after) ||
        (a.quit_after > 0 && frame >= a.quit_after))
      break;
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return 0;
}

}  // namespace trillium::player
