// The CPU evaluator: the GL renderer's image (runtime/render/renderer.h) computed on the CPU
// from the same resident scene, for every mode, with the same float arithmetic
// (shading_kernel.h) and the same passes: the id pass (rasterizer.h) over the N x N-supersampled
// target, one shaded sample per target sample, and the box resolve.
//
// Output: a linear RGBA image (row 0 at the top): RGB the pixel's mean radiance over its
// samples, A the fraction of its samples on geometry (coverage), as `trillium reference` writes
// it. Background samples see the environment (the prefiltered map's base level, nearest texel)
// or black (ShadingOptions::background). Deterministic: any thread count gives the same bytes.
#pragma once

#include <memory>

#include "format/image/image.h"
#include "runtime/cpu/rasterizer.h"
#include "runtime/cpu/shading_kernel.h"
#include "runtime/scene/resident_scene.h"
#include "runtime/scene/shading_options.h"

namespace trillium::cpu {

class CpuEvaluator {
 public:
  // Makes every visibility band of the scene resident (the evaluator reads them all).
  explicit CpuEvaluator(runtime::ResidentScene& scene);

  // The whole image; `ids` receives the id pass if not null.
  image::Image render(const runtime::ShadingOptions& options, const runtime::ImageSpec& image,
                      IdBuffer* ids = nullptr) const;
  // Shades a given id buffer (target size N W x N H, rows top-down), e.g. the GL renderer's,
  // so shading can be compared apart from rasterization. `samples` receives the unresolved
  // target (RGBA) if not null.
  image::Image shade(const runtime::ShadingOptions& options, const runtime::ImageSpec& image,
                     const IdBuffer& ids, image::Image* samples = nullptr) const;

  const runtime::ResidentScene& scene() const { return scene_; }

 private:
  runtime::ResidentScene& scene_;
  gpu::BasisTables basis_;
};

// What shade_sample() reads for `options`, from the scene's packed arrays and `basis` (the
// scene level's tables); `frame` must outlive the result.
KernelData make_kernel_data(const runtime::ResidentScene& scene, const gpu::BasisTables& basis,
                            const gpu::RenderFrame& frame, const runtime::ShadingOptions& options);

// The near plane both renderers use: 1e-4 of the scene's bounding-box diagonal (at least 1e-6 m).
float near_plane(const runtime::ResidentScene& scene);

// The N x N box resolve of a target (RGBA, rows top-down) into W x H (the order of
// shaders/render/render_resolve.comp.glsl).
image::Image resolve_samples(const image::Image& samples, int n);
// The ids of the samples across (x + 1) and down (y_down + 1) from (x, y_down), 0 outside the
// target: what shade_sample's footprint compares its own triangle with.
glm::uvec2 next_sample_ids(const IdBuffer& ids, int x, int y_down);

}  // namespace trillium::cpu
