// The GL renderer: a resident scene (runtime/scene) drawn with deferred shading, every mode of
// runtime/scene/shading_options.h, on an OpenGL 4.5 context (runtime/gl: EGL or GLFW).
//
// Passes, per frame (the CPU evaluator, runtime/cpu/evaluator.h, computes the same image):
//   1. ids      every triangle in one draw into an N W x N H R32UI target (triangle + 1) with a
//               32-bit float, reversed, infinite-far depth buffer (shaders/render/render_ids.*)
//   2. shade    one invocation per target sample (compute, 8 x 8 tiles; or a full-screen
//               fragment pass, RendererOptions::compute), one dispatch per visibility texture
//               with its V set bound: the sample's ray meets its triangle's plane, the frame is
//               rebuilt, and the mode's integral is evaluated (shaders/render/render_shade.glsl)
//   3. resolve  the N x N box average (N > 1), RGB radiance and A coverage, linear RGBA32F
// then, for a window, the embedding API's composite (runtime/embed) encodes it for display.
//
// Residency and streaming: everything but the visibility bands is uploaded at construction.
// Each V set's buffer is allocated whole (runtime/scene/set_layout_plan.h) with the bands the
// scene already holds; the others stream coarse to fine through the upload ring
// (runtime/gl/upload_ring.h: band data fetched and laid out on its worker thread, copied by the
// GPU), and a band is read by the shaders from the first frame issued after its copy (the set's
// header band_count is raised then). Frames render meanwhile with the bands resident.
//
// Coefficients stay in the archive's encoding on the GPU for V (snorm16 / snorm8 / float16 /
// float32, decoded in the shader: shaders/sparse_set.glsl); BRDF slices and tables are float32.
//
// Timing: GPU time per pass from GL_TIME_ELAPSED queries, read back without stalling
// (poll_times()), or waited for (wait_times()). Memory: gpu_memory() per part.
// All methods need the renderer's context current on the calling thread.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "format/conventions/camera.h"
#include "format/image/image.h"
#include "runtime/cpu/rasterizer.h"
#include "runtime/gl/gpu_timer.h"
#include "runtime/gl/program.h"
#include "runtime/gl/resources.h"
#include "runtime/gl/upload_ring.h"
#include "runtime/gpu/basis_tables.h"
#include "runtime/gpu/sparse_set.h"
#include "runtime/scene/memory_report.h"
#include "runtime/scene/resident_scene.h"
#include "runtime/scene/shading_options.h"

namespace trillium::render {

struct RendererOptions {
  bool compute = true;  // the shading pass as a compute shader (else fragment)
  bool stream = true;   // stream the missing bands (else upload them at once)
  size_t ring_bytes = size_t{32} << 20;
  // Shader files to use instead of render_shader_library() (tools and tests may layer their own
  // versions over it); must outlive the renderer.
  const gl::ShaderLibrary* library = nullptr;
};

struct FrameTimes {
  double ids_ms = 0.0, shade_ms = 0.0, resolve_ms = 0.0;
  double total_ms() const { return ids_ms + shade_ms + resolve_ms; }
};

class Renderer {
 public:
  // The scene must outlive the renderer (the upload worker reads its band source).
  Renderer(const runtime::ResidentScene& scene, const RendererOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Issues the finished uploads, then the frame's passes. Throws ResidentSceneError for options the
  // scene cannot serve.
  void render(const runtime::ShadingOptions& options, const runtime::ImageSpec& image);
  // The same with the camera frame given directly (runtime/embed: from a caller's matrices); the
  // image is camera.width x camera.height with ssaa x ssaa samples per pixel.
  void render(const runtime::ShadingOptions& options, const conventions::CameraFrame& camera,
              int ssaa);

  // The last frame's linear RGBA (W x H, row 0 at the top; A = coverage), waits for the GPU.
  image::Image read_linear() const;
  // The last frame's id pass (N W x N H, rows top-down; ids only).
  cpu::IdBuffer read_ids() const;
  // The last frame's targets, for passes that read them (runtime/embed's composite): the
  // resolved linear RGBA (W x H, GL rows bottom-up) and the id pass's depth (N W x N H,
  // GL_DEPTH_COMPONENT32F, near_plane() / (d . f), 0 where no triangle was drawn). Throw before
  // the first frame.
  const gl::Texture2D& output_texture() const;
  const gl::Texture2D& depth_texture() const;
  // The id pass's near plane (world units): cpu::near_plane(scene).
  float near_plane() const;

  // Streaming state: bands resident on the GPU (the minimum over visibility textures).
  int resident_bands() const;
  int total_bands() const;
  // The bands the last frame read (resident_bands() when it was issued).
  int frame_bands() const { return frame_bands_; }
  bool streaming_done() const { return resident_bands() >= total_bands(); }
  // Blocks until every band is resident (issues the copies and waits for the GPU).
  void finish_uploads();

  // Oldest finished frame's pass times (nullopt if none is ready).
  std::optional<FrameTimes> poll_times();
  // Waits for the oldest outstanding frame's times.
  std::optional<FrameTimes> wait_times();

  runtime::MemoryReport gpu_memory() const;
  const gl::UploadStats& upload_stats() const { return ring_.stats(); }

 private:
  // The frame's pass times once its resolve pass's time (nullopt: not ready) is known.
  std::optional<FrameTimes> times_after_resolve(std::optional<double> resolve_ms);
  struct VisibilitySet;
  struct LightBuffers;
  struct Targets;

  const gl::Program& shading_program(runtime::ShadingMode mode, int grid, int bands);
  const LightBuffers& light_buffers(const runtime::ShadingOptions& options);
  const gl::Buffer& paper_buffer(int level);
  void render_frame(const runtime::ShadingOptions& options, const gpu::RenderFrame& frame);
  // The lookup mode's shared lights for this frame (cpu::pack_shared_lights), or one empty header.
  std::vector<glm::vec4> shared_lights(const runtime::ShadingOptions& options,
                                       const gpu::RenderFrame& frame) const;
  void ensure_targets(int width, int height, int ssaa);
  void pump();
  const gl::ShaderLibrary& library() const;

  const runtime::ResidentScene& scene_;
  RendererOptions options_;
  gl::UploadRing ring_;
  gl::Buffer vertices_, triangles_, records_, words_, frame_ubo_;
  gpu::BasisTables basis_tables_;  // the CPU copy: the lookup mode's shared lights read it
  std::unique_ptr<gpu::GpuBasisTables> basis_;
  gl::Buffer shared_light_;  // this frame's (render_layout.h TRILLIUM_RENDER_BINDING_SHARED_LIGHT)
  std::vector<std::unique_ptr<VisibilitySet>> visibility_;
  std::vector<gl::Texture2D> environments_;      // by light (1 x 1 black without a prefiltered map)
  std::vector<gl::Texture2D> remainders_;        // by light: the lookup mode's capped remainder
  std::vector<gl::Texture2D> irradiances_;       // by light: the remainder's irradiance map
  std::vector<gl::Texture2D> remainders_above_;  // by light: R mirrored below the horizon
  std::vector<gl::Buffer> sources_;              // by light: its compact sources (render_layout.h)
  std::map<std::string, std::unique_ptr<LightBuffers>> lights_;
  std::map<int, gl::Buffer> paper_;
  std::map<std::string, gl::Program> programs_;
  gl::Program ids_program_, resolve_program_;
  std::unique_ptr<Targets> targets_;
  GLuint vao_ = 0;
  gl::GpuTimer ids_timer_{8}, shade_timer_{8}, resolve_timer_{8};
  std::vector<bool> resolve_used_;  // per outstanding frame: whether it had a resolve bracket
  int frames_ = 0;
  int frame_bands_ = 0;
};

}  // namespace trillium::render
