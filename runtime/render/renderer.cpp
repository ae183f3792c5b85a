#include "runtime/render/renderer.h"

#include <algorithm>
#include <cstring>
#include <span>

#include <fmt/core.h>

#include "format/basis/haar_basis.h"
#include "runtime/cpu/evaluator.h"
#include "runtime/cpu/light_tree.h"
#include "runtime/cpu/surface_kernel.h"
#include "runtime/gl/readback.h"
#include "runtime/gpu/environment_texture.h"
#include "runtime/lighting/irradiance_map.h"
#include "runtime/render/render_shaders.h"
#include "runtime/scene/render_frame.h"
#include "runtime/scene/set_layout_plan.h"
#include "shaders/render/render_layout.h"

namespace trillium::render {
namespace {

uint32_t groups(uint32_t n, uint32_t size) {
  return (n + size - 1) / size;
}

gl::Buffer dummy_buffer(const char* label) {
  const std::vector<uint8_t> zero(256, 0);
  return gl::Buffer(zero.size(), 0, zero.data(), label);
}

template <class T>
gl::Buffer upload(const std::vector<T>& v, const char* label) {
  if (v.empty()) return dummy_buffer(label);
  return gl::Buffer(v.size() * sizeof(T), 0, v.data(), label);
}

}  // namespace

struct Renderer::VisibilitySet {
  std::unique_ptr<gpu::GpuSparseSet> set;
  int resident = 0, total = 0;
  std::vector<std::pair<int, gl::UploadTicket>> pending;  // (band, ticket), in order
};

struct Renderer::LightBuffers {
  gl::Buffer floats, records;
};

struct Renderer::Targets {
  int width = 0, height = 0, n = 0;
  gl::Texture2D ids, depth, shaded, resolved;
  GLuint ids_fbo = 0, shade_fbo = 0;
  ~Targets() {
    if (ids_fbo) glDeleteFramebuffers(1, &ids_fbo);
    if (shade_fbo) glDeleteFramebuffers(1, &shade_fbo);
  }
  const gl::Texture2D& output() const { return n > 1 ? resolved : shaded; }
};

Renderer::Renderer(const runtime::ResidentScene& scene, const RendererOptions& options)
    : scene_(scene), options_(options), ring_(options.ring_bytes) {
  const gl::ShaderLibrary& lib = library();
  vertices_ = upload(scene.vertices, "scene vertices");
  triangles_ = upload(scene.triangles, "scene triangles");
  records_ = upload(scene.records, "scene records");
  words_ = upload(scene.words, "scene words");
  frame_ubo_ =
      gl::Buffer(sizeof(gpu::RenderFrame), GL_DYNAMIC_STORAGE_BIT, nullptr, "render frame");
  basis_tables_ = gpu::build_basis_tables(basis::HaarBasis::at_level(scene.level));
  basis_ = std::make_unique<gpu::GpuBasisTables>(basis_tables_, true);
  for (const runtime::LightData& l : scene.lights) {
    if (l.has_prefiltered) {
      environments_.push_back(
          gpu::upload_octahedral_environment(l.base_size, l.mip_count, l.prefiltered));
      remainders_.push_back(
          gpu::upload_octahedral_environment(l.base_size, l.mip_count, l.split.remainder_halves));
      irradiances_.push_back(
          gpu::upload_octahedral_environment(lighting::kIrradianceSize, 1, l.irradiance));
      remainders_above_.push_back(gpu::upload_octahedral_environment(
          l.base_size, l.mip_count, l.split.remainder_above_halves));
      sources_.push_back(upload(l.split_sources, "light sources"));
    } else {
      // The same format, levels and sampler state as a real chain: llvmpipe compiles one shader
      // variant per texture state, and this keeps it to one.
      const std::vector<uint16_t> zero(3 * (4 + 1), 0);
      environments_.push_back(gpu::upload_octahedral_environment(2, 2, zero));
      remainders_.push_back(gpu::upload_octahedral_environment(2, 2, zero));
      remainders_above_.push_back(gpu::upload_octahedral_environment(2, 2, zero));
      irradiances_.push_back(  // one 2 x 2 level, as a real map's one level
          gpu::upload_octahedral_environment(2, 1, std::span(zero).first(3 * 2 * 2)));
      sources_.push_back(upload(std::vector<glm::vec4>(1, glm::vec4(0.0f)), "no light sources"));
    }
  }
  // V sets: the resident bands now, the rest through the ring (coarse to fine).
  for (const runtime::VisibilityData& v : scene.visibility) {
    auto s = std::make_unique<VisibilitySet>();
    s->resident = v.resident_bands();
    s->total = v.layout.band_total;
    s->set = std::make_unique<gpu::GpuSparseSet>(v.layout, s->resident);
    visibility_.push_back(std::move(s));
  }
  int max_total = 0;
  for (const auto& s : visibility_) max_total = std::max(max_total, s->total);
  for (int b = 0; b < max_total; ++b) {
    for (size_t t = 0; t < visibility_.size(); ++t) {
      VisibilitySet& s = *visibility_[t];
      if (b < s.resident || b >= s.total) continue;
      const runtime::VisibilityData* v = &scene.visibility[t];
      const runtime::BandSource* source = scene.band_source.get();
      if (!source)
        throw runtime::ResidentSceneError(
            "renderer: bands to stream but the scene has no band source");
      const gpu::WordRange r = v->layout.bands[size_t(b)];
      const size_t offset = sizeof(gpu::TrilliumSparseSetHeader) + r.begin * 4;
      if (!options_.stream) {
        const std::vector<uint32_t> w = runtime::band_words(v->layout, b, source->band(t, b));
        s.set->buffer().write(offset, w.data(), w.size() * 4);
        s.set->set_band_count(uint32_t(b + 1));
        s.resident = b + 1;
        continue;
      }
      // The band is read and laid out on the ring's worker, once, at its first chunk.
      auto words = std::make_shared<std::vector<uint32_t>>();
      const gl::UploadTicket ticket = ring_.upload_buffer(
          s.set->buffer(), offset, r.bytes(),
          [v, source, t, b, words](std::span<std::byte> out, size_t at) {
            if (at == 0) *words = runtime::band_words(v->layout, b, source->band(t, b));
            std::memcpy(out.data(), reinterpret_cast<const std::byte*>(words->data()) + at,
                        out.size());
          });
      s.pending.emplace_back(b, ticket);
    }
  }
  ids_program_ = gl::Program::graphics(lib, "render_ids.vert.glsl", "render_ids.frag.glsl");
  resolve_program_ = gl::Program::compute(lib, "render_resolve.comp.glsl");
  glCreateVertexArrays(1, &vao_);
  gl::check("Renderer");
}

Renderer::~Renderer() {
  if (vao_) glDeleteVertexArrays(1, &vao_);
}

const gl::ShaderLibrary& Renderer::library() const {
  return options_.library ? *options_.library : render_shader_library();
}

void Renderer::pump() {
  ring_.pump();
  for (auto& s : visibility_) {
    while (!s->pending.empty() && ring_.issued(s->pending.front().second)) {
      s->resident = s->pending.front().first + 1;
      s->set->set_band_count(uint32_t(s->resident));
      s->pending.erase(s->pending.begin());
    }
  }
}

void Renderer::finish_uploads() {
  ring_.finish();
  pump();
}

int Renderer::resident_bands() const {
  int m = TRILLIUM_MAX_BANDS;
  for (const auto& s : visibility_) m = std::min(m, s->resident);
  return m;
}

int Renderer::total_bands() const {
  int m = 0;
  for (const auto& s : visibility_) m = std::max(m, s->total);
  return m;
}

const gl::Program& Renderer::shading_program(runtime::ShadingMode mode, int grid, int bands) {
  const std::string key =
      fmt::format("{}:{}:{}:{}", int(mode), grid, bands, options_.compute ? "c" : "f");
  if (auto it = programs_.find(key); it != programs_.end()) return it->second;
  const std::vector<gl::Define> defines = {
      {"TRILLIUM_RENDER_MODE", std::to_string(int(mode))},
      {"TRILLIUM_RENDER_GRID", std::to_string(grid)},
      {"TRILLIUM_SPARSE_BANDS", std::to_string(std::max(bands, 1))}};
  const gl::ShaderLibrary& lib = library();
  gl::Program p = options_.compute ? gl::Program::compute(lib, "render_shade.comp.glsl", defines)
                                   : gl::Program::graphics(lib, "render_fullscreen.vert.glsl",
                                                           "render_shade.frag.glsl", defines);
  return programs_.emplace(key, std::move(p)).first->second;
}

const Renderer::LightBuffers& Renderer::light_buffers(const runtime::ShadingOptions& o) {
  const int level = o.mode == runtime::ShadingMode::kPaper ? o.paper_level : 0;
  const std::string key = fmt::format("{}:{}:{}", o.light, int(o.mode), level);
  if (auto it = lights_.find(key); it != lights_.end()) return *it->second;
  auto b = std::make_unique<LightBuffers>();
  const runtime::PackedTable* t = runtime::mode_table(scene_, o);
  b->floats = t ? upload(t->floats, "light table") : dummy_buffer("no light table");
  const runtime::LightData& l = scene_.lights[size_t(o.light)];
  b->records = t ? upload(l.rotations.records, "light rotations") : dummy_buffer("no rotations");
  return *lights_.emplace(key, std::move(b)).first->second;
}

const gl::Buffer& Renderer::paper_buffer(int level) {
  if (auto it = paper_.find(level); it != paper_.end()) return it->second;
  return paper_.emplace(level, upload(scene_.paper_data(level).words, "paper data")).first->second;
}

void Renderer::ensure_targets(int width, int height, int n) {
  if (targets_ && targets_->width == width && targets_->height == height && targets_->n == n)
    return;
  targets_.reset();
  auto t = std::make_unique<Targets>();
  t->width = width;
  t->height = height;
  t->n = n;
  const int tw = width * n, th = height * n;
  t->ids = gl::Texture2D(tw, th, GL_R32UI, 1, "ids");
  t->ids.set_nearest_clamp();
  t->shaded = gl::Texture2D(tw, th, GL_RGBA32F, 1, "shaded samples");
  t->shaded.set_nearest_clamp();
  if (n > 1) {
    t->resolved = gl::Texture2D(width, height, GL_RGBA32F, 1, "resolved");
    t->resolved.set_nearest_clamp();
  }
  // A texture, not a renderbuffer: runtime/embed's composite reads it.
  t->depth = gl::Texture2D(tw, th, GL_DEPTH_COMPONENT32F, 1, "ids depth");
  t->depth.set_nearest_clamp();
  glCreateFramebuffers(1, &t->ids_fbo);
  glNamedFramebufferTexture(t->ids_fbo, GL_COLOR_ATTACHMENT0, t->ids.id(), 0);
  glNamedFramebufferTexture(t->ids_fbo, GL_DEPTH_ATTACHMENT, t->depth.id(), 0);
  glCreateFramebuffers(1, &t->shade_fbo);
  glNamedFramebufferTexture(t->shade_fbo, GL_COLOR_ATTACHMENT0, t->shaded.id(), 0);
  for (GLuint fbo : {t->ids_fbo, t->shade_fbo}) {
    const GLenum status = glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw gl::GlError(fmt::format("renderer targets ({} x {}): framebuffer incomplete (0x{:x})",
                                    tw, th, status));
    }
  }
  gl::check("Renderer targets");
  targets_ = std::move(t);
}

void Renderer::render(const runtime::ShadingOptions& o, const runtime::ImageSpec& image) {
  render_frame(o, runtime::make_render_frame(scene_, o, image));
}

void Renderer::render(const runtime::ShadingOptions& o, const conventions::CameraFrame& camera,
                      int ssaa) {
  render_frame(o, runtime::make_render_frame(scene_, o, camera, ssaa));
}

std::vector<glm::vec4> Renderer::shared_lights(const runtime::ShadingOptions& o,
                                               const gpu::RenderFrame& frame) const {
  const runtime::LightData& l = scene_.lights[size_t(o.light)];
  if (o.mode != runtime::ShadingMode::kWaveletLookup || !l.has_prefiltered) {
    return std::vector<glm::vec4>(1, glm::vec4(0.0f));
  }
  // What the CPU evaluator's make_kernel_data builds, from the same inputs.
  cpu::LightView view;
  view.remainder = &l.split.remainder;
  view.sources = l.split_sources;
  view.basis = &basis_tables_;
  return cpu::pack_shared_lights(
      view, cpu::flat_surface_rotations(frame, scene_.vertices, scene_.triangles));
}

void Renderer::render_frame(const runtime::ShadingOptions& o, const gpu::RenderFrame& frame) {
  const int n = int(frame.target.ssaa), tw = int(frame.target.width), th = int(frame.target.height);
  const int width = tw / n, height = th / n;
  pump();
  frame_bands_ = resident_bands();
  ensure_targets(width, height, n);
  const Targets& t = *targets_;
  frame_ubo_.write(0, &frame, sizeof(frame));
  frame_ubo_.bind_uniform(TRILLIUM_RENDER_UBO_FRAME);
  vertices_.bind_storage(TRILLIUM_RENDER_BINDING_VERTICES);
  triangles_.bind_storage(TRILLIUM_RENDER_BINDING_TRIANGLES);
  records_.bind_storage(TRILLIUM_RENDER_BINDING_RECORDS);
  words_.bind_storage(TRILLIUM_RENDER_BINDING_WORDS);
  const LightBuffers& lb = light_buffers(o);
  lb.floats.bind_storage(TRILLIUM_RENDER_BINDING_LIGHT_FLOATS);
  lb.records.bind_storage(TRILLIUM_RENDER_BINDING_LIGHT_RECORDS);
  if (o.mode == runtime::ShadingMode::kPaper) {
    paper_buffer(o.paper_level).bind_storage(TRILLIUM_RENDER_BINDING_PAPER);
  } else {
    if (!paper_.count(-1)) paper_.emplace(-1, dummy_buffer("no paper data"));
    paper_.at(-1).bind_storage(TRILLIUM_RENDER_BINDING_PAPER);
  }
  basis_->bind();
  // The rho slot of sparse_set.glsl is declared but never read by these shaders.
  visibility_[0]->set->bind(TRILLIUM_SET_RHO);
  environments_[size_t(o.light)].bind(TRILLIUM_UNIT_ENVIRONMENT);
  remainders_[size_t(o.light)].bind(TRILLIUM_UNIT_REMAINDER);
  irradiances_[size_t(o.light)].bind(TRILLIUM_UNIT_IRRADIANCE);
  remainders_above_[size_t(o.light)].bind(TRILLIUM_UNIT_REMAINDER_ABOVE);
  sources_[size_t(o.light)].bind_storage(TRILLIUM_RENDER_BINDING_SOURCES);
  shared_light_ = upload(shared_lights(o, frame), "shared lights");
  shared_light_.bind_storage(TRILLIUM_RENDER_BINDING_SHARED_LIGHT);

  // 1. ids.
  ids_timer_.begin();
  glBindFramebuffer(GL_FRAMEBUFFER, t.ids_fbo);
  glViewport(0, 0, tw, th);
  const GLuint zero_id[4] = {0, 0, 0, 0};
  const GLfloat zero_depth = 0.0f;
  glClearNamedFramebufferuiv(t.ids_fbo, GL_COLOR, 0, zero_id);
  glClearNamedFramebufferfv(t.ids_fbo, GL_DEPTH, 0, &zero_depth);
  glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_GREATER);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  ids_program_.use();
  ids_program_.set("u_near", cpu::near_plane(scene_));
  glBindVertexArray(vao_);
  glDrawArrays(GL_TRIANGLES, 0, GLsizei(3 * scene_.triangles.size()));
  glClipControl(GL_LOWER_LEFT, GL_NEGATIVE_ONE_TO_ONE);
  glDepthFunc(GL_LESS);
  glDisable(GL_DEPTH_TEST);
  ids_timer_.end();

  // 2. shade, one pass per visibility texture.
  const int grid = frame.table.grid == TRILLIUM_GRID_EULER_ZYZ ? TRILLIUM_GRID_EULER_ZYZ
                                                               : TRILLIUM_GRID_HOPF_ICOSA;
  shade_timer_.begin();
  if (options_.compute) {
    glBindImageTexture(TRILLIUM_RENDER_IMAGE_IDS, t.ids.id(), 0, GL_FALSE, 0, GL_READ_ONLY,
                       GL_R32UI);
    glBindImageTexture(TRILLIUM_RENDER_IMAGE_SHADED, t.shaded.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY,
                       GL_RGBA32F);
    for (size_t a = 0; a < visibility_.size(); ++a) {
      const gl::Program& p = shading_program(o.mode, grid, visibility_[a]->total);
      visibility_[a]->set->bind(TRILLIUM_SET_V);
      p.set("u_atlas", uint32_t(a));
      p.dispatch(groups(uint32_t(tw), 8), groups(uint32_t(th), 8));
    }
    glMemoryBarrier(GL_SHADER_IMAGE_ACCESS_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT |
                    GL_TEXTURE_UPDATE_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
  } else {
    glBindFramebuffer(GL_FRAMEBUFFER, t.shade_fbo);
    glViewport(0, 0, tw, th);
    const GLfloat zero[4] = {0, 0, 0, 0};
    glClearNamedFramebufferfv(t.shade_fbo, GL_COLOR, 0, zero);
    t.ids.bind(TRILLIUM_RENDER_UNIT_IDS);
    for (size_t a = 0; a < visibility_.size(); ++a) {
      const gl::Program& p = shading_program(o.mode, grid, visibility_[a]->total);
      visibility_[a]->set->bind(TRILLIUM_SET_V);
      p.set("u_atlas", uint32_t(a));
      p.use();
      glDrawArrays(GL_TRIANGLES, 0, 3);
    }
  }
  shade_timer_.end();

  // 3. resolve.
  resolve_timer_.begin();
  if (n > 1) {
    glBindImageTexture(TRILLIUM_RENDER_IMAGE_SHADED, t.shaded.id(), 0, GL_FALSE, 0, GL_READ_ONLY,
                       GL_RGBA32F);
    glBindImageTexture(TRILLIUM_RENDER_IMAGE_RESOLVED, t.resolved.id(), 0, GL_FALSE, 0,
                       GL_WRITE_ONLY, GL_RGBA32F);
    resolve_program_.dispatch(groups(uint32_t(width), 8), groups(uint32_t(height), 8));
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_TEXTURE_UPDATE_BARRIER_BIT |
                    GL_FRAMEBUFFER_BARRIER_BIT);
  }
  resolve_timer_.end();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  ++frames_;
  gl::check("Renderer::render");
}

image::Image Renderer::read_linear() const {
  if (!targets_) throw gl::GlError("Renderer::read_linear before the first frame");
  return gl::read_texture(targets_->output(), 0, 4);
}

const gl::Texture2D& Renderer::output_texture() const {
  if (!targets_) throw gl::GlError("Renderer::output_texture before the first frame");
  return targets_->output();
}

const gl::Texture2D& Renderer::depth_texture() const {
  if (!targets_) throw gl::GlError("Renderer::depth_texture before the first frame");
  return targets_->depth;
}

float Renderer::near_plane() const {
  return cpu::near_plane(scene_);
}

cpu::IdBuffer Renderer::read_ids() const {
  if (!targets_) throw gl::GlError("Renderer::read_ids before the first frame");
  const int w = targets_->ids.width(), h = targets_->ids.height();
  std::vector<uint32_t> rows(size_t(w) * size_t(h));
  targets_->ids.read(0, GL_RED_INTEGER, GL_UNSIGNED_INT, rows.data(), rows.size() * 4);
  cpu::IdBuffer ids;
  ids.width = w;
  ids.height = h;
  ids.ids.resize(rows.size());
  for (int y = 0; y < h; ++y) {
    std::memcpy(ids.ids.data() + size_t(y) * size_t(w), rows.data() + size_t(h - 1 - y) * size_t(w),
                size_t(w) * 4);
  }
  return ids;
}

std::optional<FrameTimes> Renderer::poll_times() {
  return times_after_resolve(resolve_timer_.poll());
}

std::optional<FrameTimes> Renderer::wait_times() {
  return times_after_resolve(resolve_timer_.wait());
}

std::optional<FrameTimes> Renderer::times_after_resolve(std::optional<double> resolve_ms) {
  // The GPU finishes a frame's passes in order: once the last is ready, so are the others.
  if (!resolve_ms) return std::nullopt;
  FrameTimes f;
  f.resolve_ms = *resolve_ms;
  f.ids_ms = ids_timer_.wait().value_or(0.0);
  f.shade_ms = shade_timer_.wait().value_or(0.0);
  return f;
}

runtime::MemoryReport Renderer::gpu_memory() const {
  runtime::MemoryReport m;
  // The packed arrays are uploaded as they are: their parts' bytes (buffers are at least 256 B).
  for (const runtime::PartMemory& p : scene_.packed_parts().parts) m.add_gpu(p.part, p.cpu_bytes);
  for (size_t t = 0; t < visibility_.size(); ++t) {
    const gpu::SparseSetLayout& l = scene_.visibility[t].layout;
    m.add_gpu("visibility/roots+scales", sizeof(gpu::TrilliumSparseSetHeader) + l.scales.end * 4);
    for (int b = 0; b < l.band_total; ++b)
      m.add_gpu(fmt::format("visibility/band{}", b), l.bands[size_t(b)].bytes());
  }
  for (const gl::Texture2D& e : environments_) m.add_gpu("lighting/prefiltered", e.bytes());
  for (const gl::Texture2D& e : remainders_) m.add_gpu("lighting/remainder", e.bytes());
  for (const gl::Buffer& b : sources_) m.add_gpu("lighting/sources", b.size());
  m.add_gpu("lighting/shared", shared_light_.size());  // the last frame's (pack_shared_lights)
  for (const auto& [k, b] : lights_) {
    m.add_gpu("lighting/table", b->floats.size());
    m.add_gpu("lighting/rotations", b->records.size());
  }
  for (const auto& [k, b] : paper_) m.add_gpu("paper/V+rho", b.size());
  m.add_gpu("basis-tables", basis_->bytes());
  m.add_gpu("upload-ring", ring_.capacity());
  if (targets_) {
    m.add_gpu("targets", targets_->ids.bytes() + targets_->depth.bytes() +
                             targets_->shaded.bytes() +
                             (targets_->n > 1 ? targets_->resolved.bytes() : 0));
  }
  m.add_gpu("frame", frame_ubo_.size());
  return m;
}

}  // namespace trillium::render
