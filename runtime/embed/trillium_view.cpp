// trillium::embed::View: the renderer's offscreen frame composited into the caller's
// framebuffer with the caller's depth (runtime/embed/trillium_view.h, docs/embedding.md).
#include "runtime/embed/trillium_view.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include <fmt/core.h>

#include "runtime/gl/gl.h"
#include "runtime/gl/program.h"
#include "runtime/render/render_shaders.h"
#include "runtime/render/renderer.h"
#include "runtime/scene/render_frame.h"

namespace trillium::embed {
namespace {

// The caller's GL state that draw() changes, put back when it returns (or throws).
class SavedState {
 public:
  SavedState() {
    glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &draw_fbo_);
    glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read_fbo_);
    glGetIntegerv(GL_VIEWPORT, viewport_);
    glGetIntegerv(GL_CLIP_ORIGIN, &clip_origin_);
    glGetIntegerv(GL_CLIP_DEPTH_MODE, &clip_depth_);
    glGetIntegerv(GL_DEPTH_FUNC, &depth_func_);
    glGetBooleanv(GL_DEPTH_WRITEMASK, &depth_mask_);
    glGetFloatv(GL_DEPTH_RANGE, depth_range_);
    for (int i = 0; i < 4; ++i) glGetIntegerv(kBlendStates[i], &blend_[i]);
    glGetIntegerv(GL_BLEND_EQUATION_RGB, &equation_[0]);
    glGetIntegerv(GL_BLEND_EQUATION_ALPHA, &equation_[1]);
    glGetIntegerv(GL_CURRENT_PROGRAM, &program_);
    glGetIntegerv(GL_VERTEX_ARRAY_BINDING, &vao_);
    for (size_t i = 0; i < kCapabilities.size(); ++i) enabled_[i] = glIsEnabled(kCapabilities[i]);
  }
  ~SavedState() {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, GLuint(draw_fbo_));
    glBindFramebuffer(GL_READ_FRAMEBUFFER, GLuint(read_fbo_));
    glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
    glClipControl(GLenum(clip_origin_), GLenum(clip_depth_));
    glDepthFunc(GLenum(depth_func_));
    glDepthMask(depth_mask_);
    glBlendFuncSeparate(GLenum(blend_[0]), GLenum(blend_[1]), GLenum(blend_[2]), GLenum(blend_[3]));
    glBlendEquationSeparate(GLenum(equation_[0]), GLenum(equation_[1]));
    // A program the caller deleted while current is gone once draw() used another.
    glUseProgram(glIsProgram(GLuint(program_)) ? GLuint(program_) : 0);
    glBindVertexArray(GLuint(vao_));
    for (size_t i = 0; i < kCapabilities.size(); ++i)
      enabled_[i] ? glEnable(kCapabilities[i]) : glDisable(kCapabilities[i]);
  }
  SavedState(const SavedState&) = delete;
  SavedState& operator=(const SavedState&) = delete;

  bool upper_left() const { return clip_origin_ == GL_UPPER_LEFT; }
  bool zero_to_one() const { return clip_depth_ == GL_ZERO_TO_ONE; }
  GLenum clip_origin() const { return GLenum(clip_origin_); }
  GLenum clip_depth() const { return GLenum(clip_depth_); }
  GLenum depth_func() const { return GLenum(depth_func_); }
  float range_near() const { return depth_range_[0]; }
  float range_far() const { return depth_range_[1]; }

 private:
  static constexpr GLenum kBlendStates[4] = {GL_BLEND_SRC_RGB, GL_BLEND_DST_RGB, GL_BLEND_SRC_ALPHA,
                                             GL_BLEND_DST_ALPHA};
  static constexpr std::array<GLenum, 4> kCapabilities = {GL_DEPTH_TEST, GL_BLEND, GL_CULL_FACE,
                                                          GL_SCISSOR_TEST};
  GLint draw_fbo_ = 0, read_fbo_ = 0, viewport_[4] = {}, clip_origin_ = 0, clip_depth_ = 0;
  GLint depth_func_ = 0, blend_[4] = {}, equation_[2] = {}, program_ = 0, vao_ = 0;
  GLboolean depth_mask_ = GL_TRUE;
  GLfloat depth_range_[2] = {0.0f, 1.0f};
  std::array<GLboolean, 4> enabled_{};
};

// The background pass's depth test and depth: where the caller's buffer holds its far value.
struct FarTest {
  GLenum func;
  float depth;
};

FarTest far_test(const SavedState& s) {
  switch (s.depth_func()) {
    case GL_LESS:
    case GL_LEQUAL:
      return {GL_LEQUAL, s.range_far()};
    case GL_GREATER:
    case GL_GEQUAL:
      return {GL_GEQUAL, s.range_near()};
    default:
      return {s.depth_func(), s.range_far()};
  }
}

}  // namespace

Target Target::current() {
  GLint fbo = 0, viewport[4] = {};
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &fbo);
  glGetIntegerv(GL_VIEWPORT, viewport);
  return Target{unsigned(fbo), viewport[0], viewport[1], viewport[2], viewport[3]};
}

// The composite pass (shaders/render/render_composite.frag.glsl) over the target's rectangle.
struct View::Composite {
  gl::Program program = gl::Program::graphics(
      render::render_shader_library(), "render_fullscreen.vert.glsl", "render_composite.frag.glsl");
  GLuint vao = 0;

  Composite() { glCreateVertexArrays(1, &vao); }
  ~Composite() {
    if (vao) glDeleteVertexArrays(1, &vao);
  }

  void set_uniforms(const render::Renderer& r, const Camera& camera, const Target& target,
                    const FrameSettings& s, const SavedState& saved) const {
    glProgramUniform2i(program.id(), program.uniform_location("u_origin"), target.x, target.y);
    program.set("u_samples", s.ssaa);
    program.set("u_flip", saved.upper_left() ? 1 : 0);
    program.set("u_near", r.near_plane());
    program.set("u_projection", glm::vec4(camera.depth_terms()));
    program.set("u_window", glm::vec4(saved.zero_to_one() ? 0.0f : -1.0f, saved.range_near(),
                                      saved.range_far(), far_test(saved).depth));
    program.set("u_display", s.output == Output::kDisplay ? 1 : 0);
    program.set("u_mapper", int(s.shading.tone_mapper));
    program.set("u_exposure", float(s.shading.exposure_stops));
  }

  void pass(int which) const {
    program.set("u_pass", which);
    glDrawArrays(GL_TRIANGLES, 0, 3);
  }

  void draw(const render::Renderer& r, const Camera& camera, const Target& target,
            const FrameSettings& s, bool environment, const SavedState& saved) const {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.framebuffer);
    glViewport(target.x, target.y, target.width, target.height);
    glClipControl(saved.clip_origin(), saved.clip_depth());
    glDisable(GL_CULL_FACE);
    glDisable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(saved.depth_func());
    glDepthMask(GL_TRUE);
    // Premultiplied over where the image's background is black; else written as it is.
    if (s.output == Output::kLinear && !environment) {
      glEnable(GL_BLEND);
      glBlendEquation(GL_FUNC_ADD);
      glBlendFunc(GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    } else {
      glDisable(GL_BLEND);
    }
    program.use();
    set_uniforms(r, camera, target, s, saved);
    r.output_texture().bind(0);
    r.depth_texture().bind(1);
    glBindVertexArray(vao);
    pass(0);
    if (environment) {
      glDepthMask(GL_FALSE);
      glDepthFunc(far_test(saved).func);
      pass(1);
    }
    gl::check("trillium::embed::View::draw");
  }
};

View::View(const std::string& object, const std::vector<std::string>& lights,
           const ViewOptions& options)
    : View(runtime::load_resident_scene(object, lights, options.scene,
                                        std::max(options.resident_bands, 0)),
           options) {}

View::View(runtime::ResidentScene scene, const ViewOptions& options)
    : scene_(std::make_unique<runtime::ResidentScene>(std::move(scene))) {
  render::RendererOptions ro;
  ro.compute = options.compute_shading;
  ro.stream = options.stream;
  renderer_ = std::make_unique<render::Renderer>(*scene_, ro);
  composite_ = std::make_unique<Composite>();
}

View::~View() = default;

FrameSettings View::default_settings(int light) const {
  FrameSettings s;
  runtime::ShadingOptions& o = s.shading;
  o.light = light;
  o.mode = runtime::default_shading_mode(*scene_, light);
  if (o.mode == runtime::ShadingMode::kPaper) o.paper_level = scene_->level;
  const runtime::LightData& l = scene_->lights.at(size_t(light));
  o.env_rotation_deg = l.default_rotation_deg;
  o.intensity = l.default_intensity;
  return s;
}

void View::draw(const Camera& camera, const Target& target, const FrameSettings& s) {
  if (target.width < 1 || target.height < 1) {
    throw std::invalid_argument(
        fmt::format("trillium::embed::View::draw: target {} x {}", target.width, target.height));
  }
  const SavedState saved;
  renderer_->render(s.shading, camera.frame(target.width, target.height), s.ssaa);
  const runtime::LightData& light = scene_->lights[size_t(s.shading.light)];
  const bool environment =
      s.shading.background == runtime::Background::kEnvironment && light.has_prefiltered;
  composite_->draw(*renderer_, camera, target, s, environment, saved);
}

int View::resident_bands() const {
  return renderer_->resident_bands();
}

int View::total_bands() const {
  return renderer_->total_bands();
}

void View::finish_uploads() {
  renderer_->finish_uploads();
}

float View::near_plane() const {
  return renderer_->near_plane();
}

}  // namespace trillium::embed
