// The arrays one sample of the CPU evaluator reads, as the GL renderer binds them: the CPU side
// of shaders/render/render_scene.glsl (the packed scene and the frame block of
// shaders/render/render_layout.h), shared by surface_kernel, triple_kernel and shading_kernel.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "runtime/cpu/light_tree.h"
#include "runtime/gpu/basis_tables.h"
#include "runtime/gpu/sparse_set.h"
#include "runtime/lighting/octahedral_sampler.h"
#include "runtime/scene/rotation_lookup.h"
#include "shaders/render/render_layout.h"

namespace trillium::cpu {

// Everything a sample reads (the GL renderer binds the same arrays).
struct KernelData {
  const gpu::RenderFrame* frame = nullptr;
  std::span<const gpu::RenderVertex> vertices;
  std::span<const glm::uvec4> triangles;
  std::span<const glm::uvec4> records;
  std::span<const uint32_t> words;
  std::span<const float> light_floats;                        // the mode's table (empty for lookup)
  const runtime::RotationTables* rotations = nullptr;         // the light records (table modes)
  std::span<const uint32_t> paper;                            // paper mode only
  const gpu::BasisTables* basis = nullptr;                    // the shading level's tables
  const lighting::OctahedralMipChain* environment = nullptr;  // null when the light has none
  LightView lookup_light;  // the lookup mode's split light (remainder, sources, this basis)
  // The flat surfaces' shared lights (light_tree.h pack_shared_lights) that lookup_light.shared
  // views, held here for the frame.
  std::shared_ptr<const std::vector<glm::vec4>> shared_light;
  std::vector<const gpu::SparseSetLayout*> visibility;  // V per atlas
};

// A packed word as a float, and three light floats (render_scene.glsl trillium_word_float and
// trillium_light_vec3).
inline float word_float(const KernelData& k, uint32_t w) {
  return gpu::uintBitsToFloat(k.words[w]);
}
inline glm::vec3 light_vec3(const KernelData& k, uint32_t f) {
  return glm::vec3(k.light_floats[f], k.light_floats[f + 1u], k.light_floats[f + 2u]);
}

}  // namespace trillium::cpu
