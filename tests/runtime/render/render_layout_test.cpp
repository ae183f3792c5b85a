// render_layout.h from the GLSL side (as tests/runtime/gpu's layout_probe does for gpu_layout.h):
// a RenderFrame whose fields are all distinct, uploaded as the frame block, must read back field
// by field under the same names in GLSL (std140) as in C++, and each record kind must decode to
// the same fields in both languages.
#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/gl/program.h"
#include "runtime/gl/resources.h"
#include "runtime/render/render_shaders.h"
#include "shaders/render/render_layout.h"
#include "tests/runtime/gl/gl_test_context.h"

namespace trillium::gl::testing {
std::span<const ShaderFile> render_test_shader_files();  // tests/runtime/render/shaders
}

namespace trillium {
namespace {

using gl::testing::GlTest;
using gpu::uint;

// Every field distinct: vec4 members k + 0.5 (normal floats, which a driver keeps bit-exact),
// uint members 1000 + k, by 32-bit word k of the struct.
gpu::RenderFrame distinct_frame() {
  static_assert(sizeof(gpu::RenderFrame) % 4 == 0);
  std::vector<uint32_t> words(sizeof(gpu::RenderFrame) / 4);
  const size_t floats = offsetof(gpu::RenderFrame, target) / 4;
  for (size_t k = 0; k < words.size(); ++k)
    words[k] = k < floats ? std::bit_cast<uint32_t>(float(k) + 0.5f) : uint32_t(1000 + k);
  gpu::RenderFrame f;
  std::memcpy(&f, words.data(), sizeof(f));
  return f;
}

std::vector<glm::uvec4> distinct_records() {
  std::vector<glm::uvec4> r;
  for (uint32_t i = 0; i < 9; ++i)
    r.emplace_back(100 * i + 1, 100 * i + 2, 100 * i + 3, 100 * i + 4);
  // The float fields as float bits.
  r[2] = {7u, std::bit_cast<uint>(0.25f), std::bit_cast<uint>(0.5f), std::bit_cast<uint>(2.0f)};
  r[6].w = std::bit_cast<uint>(1.75f);
  return r;
}

TEST_F(GlTest, GlslReadsTheRenderFrameAndRecordsByTheCppNames) {
  gl::ShaderLibrary lib = render::render_shader_library();
  lib.add(gl::testing::render_test_shader_files());
  const gl::Program probe = gl::Program::compute(lib, "render_layout_probe.comp.glsl");
  const gpu::RenderFrame f = distinct_frame();
  const std::vector<glm::uvec4> records = distinct_records();
  const gl::Buffer frame(sizeof(f), 0, &f);
  const gl::Buffer record_buffer(records.size() * sizeof(glm::uvec4), 0, records.data());
  gl::Buffer out(4096, 0);
  frame.bind_uniform(TRILLIUM_RENDER_UBO_FRAME);
  record_buffer.bind_storage(TRILLIUM_RENDER_BINDING_RECORDS);
  out.bind_storage(TRILLIUM_RENDER_BINDING_WORDS);
  probe.dispatch(1);
  const auto got = out.read_all<uint32_t>();

  std::vector<uint32_t> want;
  auto put = [&](auto v) {
    static_assert(sizeof(v) == 4);
    want.push_back(std::bit_cast<uint32_t>(v));
  };
  auto put3 = [&](const glm::vec3& v) {
    for (int k = 0; k < 3; ++k) put(v[k]);
  };
  auto put4 = [&](const glm::vec4& v) {
    for (int k = 0; k < 4; ++k) put(v[k]);
  };
  for (const glm::vec4& v : {f.camera_position, f.camera_forward, f.camera_right, f.camera_up,
                             f.image, f.env_rotation0, f.env_rotation1, f.env_rotation2, f.light})
    put4(v);
  for (uint v : {f.target.ssaa,
                 f.target.width,
                 f.target.height,
                 f.target.normal_maps,
                 f.mode.shading,
                 f.mode.table_interpolate,
                 f.mode.texel_bilinear,
                 f.mode.background,
                 f.budget.band_limit,
                 f.budget.node_cap,
                 f.budget.paper_level,
                 f.budget.v_level,
                 f.table.grid,
                 f.table.dim0,
                 f.table.dim1,
                 f.table.dim2,
                 f.table_layout.samples,
                 f.table_layout.stride,
                 f.table_layout.base,
                 f.table_layout.unused,
                 f.hopf.root_edges,
                 f.hopf.inner,
                 f.hopf.leaf_corners,
                 f.hopf.vertex_frames,
                 f.records_a.primitives,
                 f.records_a.materials,
                 f.records_a.material_lobes,
                 f.records_a.lobes,
                 f.records_b.atlases,
                 f.records_b.weight_textures,
                 f.records_b.normal_maps,
                 f.records_b.rho_items,
                 f.words_a.rho_nodes,
                 f.words_a.atlas_count,
                 f.words_a.lobe_models,
                 f.words_a.exact_lobes})
    put(v);
  const size_t frame_words = want.size();
  EXPECT_EQ(frame_words * 4, sizeof(gpu::RenderFrame)) << "every field of the frame is probed";

  const gpu::PrimitiveRecord p = gpu::trillium_primitive_record(records[0]);
  for (uint v : {p.material, p.atlas, p.flags, p.normal_map}) put(v);
  const gpu::MaterialRecord m = gpu::trillium_material_record(records[1]);
  for (uint v : {m.first_lobe, m.lobe_count, m.weight_texture}) put(v);
  const gpu::MaterialLobeRecord ml = gpu::trillium_material_lobe_record(records[2]);
  put(ml.lobe);
  put3(ml.weight);
  const gpu::LobeRecord l = gpu::trillium_lobe_record(records[3]);
  for (uint v : {l.first_rho_item, l.view_resolution, l.energy_base, l.albedo_samples}) put(v);
  const gpu::AtlasRecord a = gpu::trillium_atlas_record(records[4]);
  for (uint v : {a.width, a.height, a.item_map, a.items}) put(v);
  const gpu::WeightTextureRecord w = gpu::trillium_weight_texture_record(records[5]);
  for (uint v : {w.width, w.height, w.lobe_count, w.texels}) put(v);
  const gpu::NormalMapRecord n = gpu::trillium_normal_map_record(records[6]);
  for (uint v : {n.width, n.height, n.texels}) put(v);
  put(n.scale);
  const gpu::RhoItemRecord h = gpu::trillium_rho_item_record(records[7]);
  for (uint v : {h.roots, h.first_entry, h.entry_count, h.coefficients}) put(v);
  put(gpu::trillium_lobe_model_known(records[8]) ? 1u : 0u);

  ASSERT_GE(got.size(), want.size());
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(got[k], want[k]) << (k < frame_words ? "frame word " : "record word ")
                               << (k < frame_words ? k : k - frame_words);
  }
  // Each record's encoding round-trips through its decoding.
  EXPECT_EQ(gpu::pack_record(p), records[0]);
  EXPECT_EQ(gpu::pack_record(ml), records[2]);
  EXPECT_EQ(gpu::pack_record(l), records[3]);
  EXPECT_EQ(gpu::pack_record(a), records[4]);
  EXPECT_EQ(gpu::pack_record(w), records[5]);
  EXPECT_EQ(gpu::pack_record(n), records[6]);
  EXPECT_EQ(gpu::pack_record(h), records[7]);
  EXPECT_EQ(gpu::pack_record(m), glm::uvec4(records[1].x, records[1].y, records[1].z, 0u));
}

}  // namespace
}  // namespace trillium
