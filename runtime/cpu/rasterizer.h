// A CPU rasterizer producing the GL renderer's id pass (shaders/render/render_ids.*.glsl):
// the same projection (camera convention of format/conventions/camera.h, x_ndc = (d . r) /
// ((d . f) tan(fov_x / 2)), likewise y, reversed infinite-far depth near / (d . f)), triangles
// clipped at the near plane, vertices snapped to 1/256 pixel (GL_SUBPIXEL_BITS = 8, as llvmpipe
// and NVIDIA) and covered by exact integer edge functions: a sample is inside where all three
// are positive, or zero on a top or left edge (in GL's window coordinates, y up); depth test
// GREATER in triangle order (the first of equal depths wins), like GL's.
//
// Output rows are top-down (row 0 = the image's top), one entry per sample of the target:
//   ids           triangle index + 1, 0 for the background
//   depth         near / (d . f) interpolated linearly in screen space (0 for the background)
//   barycentrics  perspective-correct (w0, w1, w2) of the triangle's vertices
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "shaders/render/render_layout.h"

namespace trillium::cpu {

struct IdBuffer {
  int width = 0, height = 0;
  std::vector<uint32_t> ids;
  std::vector<float> depth;
  std::vector<glm::vec3> barycentrics;
  uint32_t at(int x, int y_down) const { return ids[size_t(y_down) * size_t(width) + size_t(x)]; }
};

// target: frame.target.width x frame.target.height samples (N W x N H).
IdBuffer rasterize(std::span<const gpu::RenderVertex> vertices,
                   std::span<const glm::uvec4> triangles, const gpu::RenderFrame& frame,
                   float near_plane);

}  // namespace trillium::cpu
