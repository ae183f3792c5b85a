// shaders/octahedral_map.glsl against the CPU mirror (runtime/lighting/octahedral_sampler.h):
// the same prefiltered chain (float16 texels uploaded bit for bit), random directions and uv
// including seams, corners and poles, mip levels and fractional lods beyond both ends.
//
// Tolerances: filtering at a given uv: |gpu - cpu| <= 1e-6 |cpu| per channel (texels in
// [0.1, 10]); the map itself: 2e-6 in uv and direction (both sides use the same arctangent
// polynomial, but divisions, sqrt, sin and cos may differ between drivers by a few ulps);
// mean(direction, omega), where the GPU maps the direction itself: 1e-6 |cpu| plus that
// query's uv difference times the filter's steepest slope (N x the texel range 9.9 per unit uv).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

#include "format/conventions/octahedral_map.h"
#include "runtime/gl/program.h"
#include "runtime/gpu/environment_texture.h"
#include "runtime/lighting/octahedral_sampler.h"
#include "shaders/gpu_layout.h"
#include "tests/runtime/gl/gl_test_context.h"

namespace trillium::gl::testing {
std::span<const trillium::gl::ShaderFile> lighting_test_shader_files();
}

namespace trillium::lighting {
namespace {

using gl::testing::GlTest;

TEST_F(GlTest, GlslOctahedralSamplingMatchesTheCpuMirror) {
  const int n = 64;
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<float> value(0.1f, 10.0f);
  std::vector<glm::vec3> base(size_t(n) * n);
  for (auto& t : base) t = {value(rng), value(rng), value(rng)};
  const OctahedralMipChain exact = OctahedralMipChain::from_base(n, base);
  std::vector<uint16_t> halves;  // the format's layout: RGB half, level-major
  for (int m = 0; m < exact.levels(); ++m) {
    for (const glm::vec3& t : exact.level(m)) {
      for (int c = 0; c < 3; ++c) halves.push_back(glm::packHalf1x16(t[c]));
    }
  }
  const OctahedralMipChain chain = OctahedralMipChain::from_half(n, exact.levels(), halves);
  const gl::Texture2D env = gpu::upload_octahedral_environment(n, exact.levels(), halves);
  EXPECT_EQ(env.bytes(), halves.size() * 2);
  // Queries: random directions and uv, plus the seams, the corners and the poles.
  std::vector<glm::vec4> q, p;
  std::uniform_real_distribution<float> u(0, 1), lod(-1.5f, float(exact.levels()) + 0.5f);
  std::normal_distribution<float> g;
  auto add = [&](glm::vec3 d, glm::vec2 uv, float l) {
    const int level = std::clamp(int(std::floor(u(rng) * exact.levels())), 0, exact.levels() - 1);
    const float omega = float(4 * 3.14159265358979 / (n * n)) * std::exp2(2.0f * lod(rng));
    q.emplace_back(d, l);
    p.emplace_back(uv, float(level), omega);
  };
  for (int k = 0; k < 4000; ++k) {
    const glm::vec3 d = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    add(d, conventions::octahedral_uv(d), k % 5 == 0 ? std::round(lod(rng)) : lod(rng));
  }
  for (int k = 0; k <= 256; ++k) {
    const float a = k / 256.0f;
    for (glm::vec2 uv : {glm::vec2(0, a), glm::vec2(1, a), glm::vec2(a, 0), glm::vec2(a, 1),
                         glm::vec2(a, 1 - a), glm::vec2(0.5f * a, 0.5f + 0.5f * a)}) {
      add(conventions::octahedral_direction(uv), uv, lod(rng));
    }
  }
  for (glm::vec3 d :
       {glm::vec3(0, 1, 0), glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0),
        glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(-0.0f, -1, 0), glm::vec3(1, 0, -0.0f)}) {
    add(d, conventions::octahedral_uv(d), lod(rng));
  }

  gl::ShaderLibrary lib = gl::ShaderLibrary::builtin();
  lib.add(gl::testing::lighting_test_shader_files());
  const gl::Program probe = gl::Program::compute(lib, "octa_probe.comp.glsl");
  const gl::Buffer qb = gl::Buffer::from(std::span<const glm::vec4>(q));
  const gl::Buffer pb = gl::Buffer::from(std::span<const glm::vec4>(p));
  const gl::Buffer out(q.size() * 5 * sizeof(glm::vec4), 0);
  qb.bind_storage(0);
  pb.bind_storage(1);
  out.bind_storage(2);
  env.bind(TRILLIUM_UNIT_ENVIRONMENT);
  probe.set("u_count", uint32_t(q.size()));
  probe.dispatch(uint32_t((q.size() + 63) / 64));
  const auto r = out.read_all<glm::vec4>();

  double uv_err = 0, dir_err = 0, bil_err = 0, tri_err = 0, mean_err = 0;
  for (size_t i = 0; i < q.size(); ++i) {
    const glm::vec3 d(q[i]);
    const glm::vec2 uv(p[i]);
    const int level = int(p[i].z);
    const float omega = p[i].w;
    uv_err =
        std::max(uv_err, double(glm::length(glm::vec2(r[5 * i]) - conventions::octahedral_uv(d))));
    dir_err = std::max(dir_err, double(glm::length(glm::vec3(r[5 * i + 1]) -
                                                   conventions::octahedral_direction(uv))));
    auto rel = [](glm::vec3 gpu, glm::vec3 cpu) {
      double e = 0;
      for (int c = 0; c < 3; ++c)
        e = std::max(e, std::fabs(double(gpu[c]) - cpu[c]) / std::fabs(cpu[c]));
      return e;
    };
    bil_err = std::max(bil_err, rel(glm::vec3(r[5 * i + 2]), chain.bilinear(level, uv)));
    tri_err = std::max(tri_err, rel(glm::vec3(r[5 * i + 3]), chain.trilinear(uv, q[i].w)));
    const double duv = glm::length(glm::vec2(r[5 * i]) - conventions::octahedral_uv(d));
    const glm::vec3 mean_cpu = chain.mean(d, omega);
    for (int c = 0; c < 3; ++c) {
      const double e = std::fabs(double(r[5 * i + 4][c]) - mean_cpu[c]);
      EXPECT_LE(e, 1e-6 * std::fabs(mean_cpu[c]) + duv * n * 9.9 * 2) << "query " << i;
      mean_err = std::max(mean_err, e / std::fabs(mean_cpu[c]));
    }
  }
  std::printf(
      "%zu queries: uv %.2e, direction %.2e, bilinear %.2e rel, trilinear %.2e rel, "
      "mean(direction) %.2e rel\n",
      q.size(), uv_err, dir_err, bil_err, tri_err, mean_err);
  EXPECT_LE(uv_err, 2e-6);
  EXPECT_LE(dir_err, 2e-6);
  EXPECT_LE(bil_err, 1e-6);
  EXPECT_LE(tri_err, 1e-6);
}

}  // namespace
}  // namespace trillium::lighting
