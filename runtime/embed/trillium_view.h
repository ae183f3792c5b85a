// Trillium inside your renderer: a relit object drawn into your frame, on your GL 4.5 context.
//
//   find_package(Trillium CONFIG REQUIRED COMPONENTS format runtime)
//   target_link_libraries(app PRIVATE Trillium::runtime)
//   #include "runtime/embed/trillium_view.h"
//
//   trillium::embed::View view("object.glb", {"light.glb"});      // your context is current
//   trillium::embed::FrameSettings settings = view.default_settings();
//   // every frame, with your framebuffer bound and your viewport set:
//   settings.shading.env_rotation_deg = angle;                      // anything may change
//   view.draw(trillium::embed::Camera(view_matrix, projection), trillium::embed::Target::current(),
//             settings);
//
// samples/embed/ is a complete program; docs/embedding.md explains the design.
//
// WHO OWNS WHAT. You own the OpenGL 4.5 core context (current on the calling thread for every
// call here, the constructor and destructor included), the framebuffer, its depth buffer and the
// camera. Trillium owns the loaded archives, their GPU buffers and its offscreen passes. There is
// no GLFW and no EGL here: Trillium calls core GL entry points, which libOpenGL (glvnd)
// dispatches to whatever context is current, so any window system or loader works. This header
// includes no GL header, so it sits beside your loader's.
//
// DATA IN.
//   Camera         your view matrix (world to eye, rigid: rotation and translation) and your
//                  projection (a symmetric perspective: any near, finite or infinite far,
//                  standard or reversed depth), column-major as glm and glUniformMatrix4fv take
//                  them. World units are the archive's (glTF: metres, +Y up).
//   Target         the framebuffer (0: the default one) and the rectangle of it to draw; the
//                  object is rendered at that rectangle's size.
//   FrameSettings  runtime::ShadingOptions (runtime/scene/shading_options.h: mode, light,
//                  environment rotation and intensity, band and node budgets, background, tone
//                  mapper) plus N x N supersampling and the output encoding. Everything may
//                  change from one frame to the next; a mode's shaders compile on first use.
//
// DATA OUT: what draw() writes into your framebuffer, inside the rectangle only.
//   Colour  linear radiance RGB, A = the object's coverage of the pixel (N x N samples).
//           Background black (kBlack): pixels the object misses are left alone and covered ones
//           blend premultiplied-over your colour (dst = src + (1 - A) dst), so silhouettes are
//           antialiased against your scene. Background environment: the object's pixels are
//           written as they are, and the environment fills the pixels where your depth buffer
//           still holds its far value (a sky box behind everything you drew).
//           Output::kDisplay writes exposure, tone mapper and sRGB encoding instead (A = 1),
//           for a plain 8-bit window framebuffer.
//   Depth   the object's own depth in your convention, so it composites with everything else
//           you draw, before or after: each covered pixel is depth-tested with your
//           glDepthFunc (as set when you call draw()) and writes your depth buffer.
//
// HOW THE DEPTH COMPOSITE WORKS (why it matches your scene). The object is rendered offscreen
// first (Trillium's deferred passes: an id pass with its own reversed, infinite-far float depth,
// per-sample shading, the N x N resolve) with the camera read from your matrices: the eye and
// axes from the view, tan(fov / 2) from the projection's diagonal. Then one full-screen pass
// over your rectangle writes each covered pixel with gl_FragDepth = your projection of the
// pixel's nearest sample's eye depth, through your glClipControl depth mode and glDepthRange,
// as GL maps your own triangles. Pixels nearer than your near plane or beyond your far plane
// are discarded, as your geometry there would be clipped. With a GL_UPPER_LEFT clip origin the
// image is flipped to match.
//
// GL STATE. draw() restores what it changes of: the draw and read framebuffer bindings, the
// viewport, clip control, depth test, depth function and mask, blending, face culling, the
// scissor test, the program and the vertex array. Buffer, texture and image bindings at
// Trillium's binding points (shaders/render/render_layout.h) are left changed.
//
// STREAMING. The object's first ViewOptions::resident_bands visibility bands are uploaded at
// construction; the finer bands stream in (coarse to fine, on a worker thread and the GPU's copy
// engine) while you draw, and each frame reads the bands resident when it is issued.
//
// ERRORS. Loading throws runtime::ResidentSceneError or format errors naming the file and the
// problem; draw() throws runtime::ResidentSceneError for settings the archives cannot serve (e.g.
// wavelet-lookup on a light without a prefiltered map) and std::invalid_argument for a camera it
// cannot use (not a rigid view, not a symmetric perspective); GL errors throw gl::GlError.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "format/conventions/camera.h"
#include "runtime/scene/resident_scene.h"
#include "runtime/scene/shading_options.h"

namespace trillium::render {
class Renderer;
}

namespace trillium::embed {

// A camera: where the object is seen from (the frame of format/conventions/camera.h) and how
// its depth maps into your depth buffer.
class Camera {
 public:
  // Your matrices, column-major: view (world to eye, rigid) and projection (symmetric
  // perspective, w_clip = -z_eye). Throws std::invalid_argument naming what does not fit.
  Camera(const glm::mat4& view, const glm::mat4& projection);
  Camera(const float view[16], const float projection[16]);

  // The look-at camera of format/conventions/camera.h (what trillium-player --camera means: the
  // full vertical field of view, tan(fov_x / 2) = aspect tan(fov_y / 2) of the target), with the
  // depth of glm::perspective(fov_y, aspect, near, far); far may be infinity.
  static Camera look_at(const glm::dvec3& eye, const glm::dvec3& target, const glm::dvec3& up,
                        double fov_y_deg, double near, double far);

  // The camera frame for a width x height image.
  conventions::CameraFrame frame(int width, int height) const;
  // (P22, P32, P23, P33) of the projection: the terms that map eye z to clip z and w.
  glm::dvec4 depth_terms() const { return depth_terms_; }

 private:
  struct LookAt {
    glm::dvec3 eye, target, up;
    double fov_y_deg;
  };
  Camera() = default;
  std::optional<LookAt> look_at_;   // the look-at camera, else frame_ (from your matrices)
  conventions::CameraFrame frame_;  // its width and height are the target's, at frame()
  glm::dvec4 depth_terms_{0.0};
};

// Where draw() writes: a framebuffer name (0: the default framebuffer) and a rectangle of it in
// window coordinates (lower-left origin, pixels).
struct Target {
  unsigned framebuffer = 0;
  int x = 0, y = 0, width = 0, height = 0;
  // The bound draw framebuffer and the current viewport.
  static Target current();
};

enum class Output {
  kLinear,   // linear radiance, A = coverage (an RGBA16F / RGBA32F target)
  kDisplay,  // exposure, tone mapper, sRGB encoding; A = 1 (an 8-bit window)
};

struct FrameSettings {
  runtime::ShadingOptions shading;  // mode, light, environment, budgets, background, display
  int ssaa = 1;                     // N x N samples per pixel, box-averaged (1..8)
  Output output = Output::kLinear;
};

struct ViewOptions {
  int resident_bands = 1;       // visibility bands uploaded at construction (the rest stream)
  bool stream = true;           // false: every band uploaded at construction
  bool compute_shading = true;  // the shading pass as a compute shader (else a fragment pass)
  runtime::SceneOptions scene;  // normal maps, resource budgets (runtime/scene/resident_scene.h)
};

// One object archive under one or more light archives, drawn into your frames.
class View {
 public:
  // Reads the object (its first options.resident_bands bands) and every light archive, then
  // uploads them: your context must be current.
  View(const std::string& object, const std::vector<std::string>& lights,
       const ViewOptions& options = {});
  // A scene you loaded yourself (runtime::load_resident_scene), moved in.
  explicit View(runtime::ResidentScene scene, const ViewOptions& options = {});
  ~View();
  View(const View&) = delete;
  View& operator=(const View&) = delete;

  // The settings the archives were baked for: the mode that fits them (paper for the paper
  // preset, else wavelet-lookup with a prefiltered map, else wavelet-table) and the light's
  // default environment rotation and intensity.
  FrameSettings default_settings(int light = 0) const;

  // Renders the object with `camera` at the target's size and composites it into the target.
  void draw(const Camera& camera, const Target& target, const FrameSettings& settings);

  // Streaming: bands resident on the GPU and in the archive; finish_uploads() blocks until all
  // of them are.
  int resident_bands() const;
  int total_bands() const;
  bool streaming_done() const { return resident_bands() >= total_bands(); }
  void finish_uploads();

  // The id pass's near plane (world units): a projection whose near is at most this one clips
  // nothing of the object.
  float near_plane() const;
  const runtime::ResidentScene& scene() const { return *scene_; }
  // The renderer underneath (runtime/render/renderer.h): per-pass GPU times, memory, uploads.
  render::Renderer& renderer() { return *renderer_; }

 private:
  struct Composite;
  std::unique_ptr<runtime::ResidentScene> scene_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<Composite> composite_;
};

}  // namespace trillium::embed
