// The Monte Carlo reference renderer: camera rays through jittered, stratified points of each
// pixel's square (DESIGN.md §1: a pixel's value is the average over its square), each shaded by
// the direct-lighting estimator of integrator.h.
//
// Output: a linear RGBA float image, row 0 at the top. RGB is the pixel's mean radiance (rays
// that miss every mesh see the lighting, as a camera would); A is the fraction of the pixel's
// samples whose camera ray hit geometry (coverage).
//
// Pixel samples: spp = rows x cols with rows <= cols the most nearly square factor pair; sample
// k lies in stratum (k / cols, k % cols) of the pixel, jittered uniformly inside it.
//
// Determinism: pixel (x, y) draws all its random numbers from pixel_rng(seed, x, y, width), so
// the image is bit-identical for a given seed, spp and scene whatever the thread count.
#pragma once

#include <cstdint>
#include <functional>

#include "format/image/image.h"
#include "pipeline/import/scene_import.h"
#include "pipeline/reference/lighting.h"

namespace trillium::reference {

struct RenderOptions {
  int width = 0, height = 0;  // 0: the scene's image size
  int spp = 64;
  uint64_t seed = 0;
  int threads = 0;  // 0: every hardware thread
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

// The (rows, cols) stratification of spp samples.
void stratification(int spp, int* rows, int* cols);

image::Image render(const pipeline::LoadedScene& scene, const Lighting& lighting,
                    const RenderOptions& options, RenderStats* stats = nullptr);

}  // namespace trillium::reference
