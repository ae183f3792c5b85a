#include "runtime/cpu/evaluator.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>

#include "format/basis/haar_basis.h"
#include "runtime/scene/render_frame.h"

namespace trillium::cpu {

float near_plane(const runtime::ResidentScene& scene) {
  const float diag = glm::length(scene.bounds_max - scene.bounds_min);
  return std::max(1e-4f * diag, 1e-6f);
}

CpuEvaluator::CpuEvaluator(runtime::ResidentScene& scene)
    : scene_(scene), basis_(gpu::build_basis_tables(basis::HaarBasis::at_level(scene.level))) {
  scene_.ensure_all_bands();
}

glm::uvec2 next_sample_ids(const IdBuffer& ids, int x, int y_down) {
  return {x + 1 < ids.width ? ids.at(x + 1, y_down) : 0u,
          y_down + 1 < ids.height ? ids.at(x, y_down + 1) : 0u};
}

image::Image resolve_samples(const image::Image& samples, int n) {
  const int w = samples.width / n, h = samples.height / n;
  image::Image out(w, h, 4);
  const int th = samples.height;
  for (int i = 0; i < h; ++i) {
    const int yg = h - 1 - i;  // GL row of the output pixel
    for (int j = 0; j < w; ++j) {
      glm::vec4 sum(0.0f);
      for (int b = 0; b < n; ++b) {
        const int row = th - 1 - (yg * n + b);  // top-down row of GL sample row yg n + b
        for (int a = 0; a < n; ++a) {
          const int col = j * n + a;
          sum = sum + glm::vec4(samples.at(col, row, 0), samples.at(col, row, 1),
                                samples.at(col, row, 2), samples.at(col, row, 3));
        }
      }
      const glm::vec4 m = sum / float(n * n);
      for (int c = 0; c < 4; ++c) out.at(j, i, c) = m[c];
    }
  }
  return out;
}

KernelData make_kernel_data(const runtime::ResidentScene& scene, const gpu::BasisTables& basis,
                            const gpu::RenderFrame& frame, const runtime::ShadingOptions& options) {
  KernelData k;
  k.frame = &frame;
  k.vertices = scene.vertices;
  k.triangles = scene.triangles;
  k.records = scene.records;
  k.words = scene.words;
  k.basis = &basis;
  const runtime::LightData& light = scene.lights[size_t(options.light)];
  k.environment = light.has_prefiltered ? &light.chain : nullptr;
  if (light.has_prefiltered) {
    k.lookup_light.remainder = &light.split.remainder;
    k.lookup_light.remainder_above = &light.split.remainder_above;
    k.lookup_light.irradiance = &light.irradiance_chain;
    k.lookup_light.sources = light.split_sources;
    k.lookup_light.basis = &basis;
    if (options.mode == runtime::ShadingMode::kWaveletLookup) {
      const std::vector<glm::mat3> flat =
          flat_surface_rotations(frame, scene.vertices, scene.triangles);
      k.shared_light =
          std::make_shared<const std::vector<glm::vec4>>(pack_shared_lights(k.lookup_light, flat));
      k.lookup_light.shared = *k.shared_light;
    }
  }
  if (const runtime::PackedTable* t = runtime::mode_table(scene, options)) {
    k.light_floats = t->floats;
    k.rotations = &light.rotations;
  }
  if (options.mode == runtime::ShadingMode::kPaper)
    k.paper = scene.paper_data(options.paper_level).words;
  for (const runtime::VisibilityData& v : scene.visibility) k.visibility.push_back(&v.layout);
  return k;
}

image::Image CpuEvaluator::shade(const runtime::ShadingOptions& options,
                                 const runtime::ImageSpec& spec, const IdBuffer& ids,
                                 image::Image* samples_out) const {
  const gpu::RenderFrame frame = runtime::make_render_frame(scene_, options, spec);
  if (ids.width != int(frame.target.width) || ids.height != int(frame.target.height)) {
    throw runtime::ResidentSceneError(
        "CpuEvaluator::shade: the id buffer does not have the target's size");
  }
  const KernelData k = make_kernel_data(scene_, basis_, frame, options);
  image::Image samples(ids.width, ids.height, 4);
  tbb::parallel_for(
      tbb::blocked_range<int>(0, ids.height), [&](const tbb::blocked_range<int>& rows) {
        for (int y = rows.begin(); y < rows.end(); ++y) {
          for (int x = 0; x < ids.width; ++x) {
            const glm::vec4 v =
                shade_sample(k, ids.at(x, y), uint32_t(x), uint32_t(y), next_sample_ids(ids, x, y));
            for (int c = 0; c < 4; ++c) samples.at(x, y, c) = v[c];
          }
        }
      });
  image::Image out =
      frame.target.ssaa == 1u ? samples : resolve_samples(samples, int(frame.target.ssaa));
  if (samples_out) *samples_out = std::move(samples);
  return out;
}

image::Image CpuEvaluator::render(const runtime::ShadingOptions& options,
                                  const runtime::ImageSpec& spec, IdBuffer* ids_out) const {
  const gpu::RenderFrame frame = runtime::make_render_frame(scene_, options, spec);
  IdBuffer ids = rasterize(scene_.vertices, scene_.triangles, frame, near_plane(scene_));
  image::Image img = shade(options, spec, ids);
  if (ids_out) *ids_out = std::move(ids);
  return img;
}

}  // namespace trillium::cpu
