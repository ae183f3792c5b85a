// The Monte Carlo reference renderer: camera rays through sample points of each pixel's square
// (docs/design.md §1: a pixel's value is the average over its square), each shaded by the
// direct-lighting estimator of integrator.h with the uniforms of sampler.h.
//
// Output: a linear RGBA float image, row 0 at the top. RGB is the pixel's mean radiance (rays
// that miss every mesh see the lighting, as a camera would); A is the fraction of the pixel's
// samples whose camera ray hit geometry (coverage).
//
// Two ways to say how long to render:
//   render()           a fixed number of samples per pixel: samples [0, spp) of the pixel's
//                      sequence for the seed.
//   render_to_noise()  until the image's own noise, estimated from two independent halves,
//                      reaches a target PSNR, or until a time budget runs out (NoiseTarget).
//                      The halves use independent scrambles (seeds `seed` and
//                      half_seed(seed)), so the estimate is unbiased for the noise of the image
//                      returned, their average; each half grows by doubling, so its sample
//                      count stays a power of two where the Sobol points are nets.
//
// Determinism: pixel (x, y) draws all its uniforms from PixelSampler(seed, y * width + x), so
// the image is bit-identical for a given seed, spp and scene whatever the thread count (and a
// render_to_noise that stops on its PSNR target, not on time, is too).
#pragma once

#include <cstdint>
#include <functional>

#include "format/image/image.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/reference/lighting.h"
#include "pipeline/reference/sampler.h"

namespace trillium::reference {

struct RenderOptions {
  int width = 0, height = 0;  // 0: the scene's image size
  int spp = 64;               // render() only
  uint64_t seed = 0;
  int threads = 0;  // 0: every hardware thread
  SamplerKind sampler = SamplerKind::kOwenSobol;
  // Called with the fraction done, from the worker threads (never concurrently, and with
  // non-decreasing values).
  std::function<void(double)> progress;
};

struct RenderStats {
  double seconds = 0.0;        // rendering only (not loading, not the BVH build)
  double build_seconds = 0.0;  // Embree scene build
  int64_t camera_samples = 0;  // width * height * spp
  int width = 0, height = 0, spp = 0;
  int threads = 0;  // worker threads used
  double samples_per_second() const { return seconds > 0 ? camera_samples / seconds : 0.0; }
};

image::Image render(const pipeline::LoadedScene& scene, const Lighting& lighting,
                    const RenderOptions& options, RenderStats* stats = nullptr);

// The noise of an image that is the average of two independent renders a and b of the same
// scene, over the pixels both cover (A > 0), RGB values:
//   rmse = sqrt(mean((a - b)^2) / 4)   (the average's per-value variance is E(a - b)^2 / 4)
//   peak = P, the 99.5th percentile of the average's values (as metrics.h's PSNR)
//   psnr = 20 log10(P / rmse): what the average would score against its own infinite-spp limit.
struct NoiseEstimate {
  double rmse = 0.0, peak = 0.0, psnr_db = 0.0;
  size_t values = 0;  // RGB values compared
};
// With `mask` (1 channel, the image's size), only the pixels whose mask value is > 0.5 count: the
// noise of the pixels a comparison will score (trillium sweep --score-on meshes).
NoiseEstimate estimate_noise(const image::Image& a, const image::Image& b,
                             const image::Image* mask = nullptr);

// When render_to_noise stops: whichever comes first.
struct NoiseTarget {
  double psnr_db = 0.0;   // > 0: once NoiseEstimate::psnr_db reaches it
  double seconds = 0.0;   // > 0: before rendering time would pass it (no pass is started that
                          // is predicted to end after it)
  int max_spp = 1 << 16;  // never more samples per pixel than this (both halves together)
  const image::Image* mask = nullptr;  // the pixels the noise is estimated over (estimate_noise)
};

struct NoiseRender {
  image::Image image;  // the average of the two halves
  NoiseEstimate noise;
  RenderStats stats;     // spp: both halves together
  bool reached = false;  // the PSNR target was met
  int passes = 0;
};

// The seed of render_to_noise's second half.
uint64_t half_seed(uint64_t seed);

// options.spp is ignored. Requires target.psnr_db > 0 or target.seconds > 0.
NoiseRender render_to_noise(const pipeline::LoadedScene& scene, const Lighting& lighting,
                            const RenderOptions& options, const NoiseTarget& target);

}  // namespace trillium::reference
