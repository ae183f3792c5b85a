#include "pipeline/reference/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "format/conventions/camera.h"
#include "pipeline/reference/integrator.h"
#include "pipeline/reference/random.h"
#include "pipeline/reference/ray_tracer.h"

namespace trillium::reference {

void stratification(int spp, int* rows, int* cols) {
  int r = int(std::sqrt(double(spp)));
  while (r > 1 && spp % r != 0) --r;
  *rows = std::max(1, r);
  *cols = spp / *rows;
}

image::Image render(const pipeline::LoadedScene& scene, const Lighting& lighting,
                    const RenderOptions& options, RenderStats* stats) {
  const int width = options.width > 0 ? options.width : scene.desc.width;
  const int height = options.height > 0 ? options.height : scene.desc.height;
  if (width <= 0 || height <= 0) throw std::invalid_argument("render: empty image size");
  if (options.spp <= 0) throw std::invalid_argument("render: spp must be positive");
  const int spp = options.spp;
  int strata_rows, strata_cols;
  stratification(spp, &strata_rows, &strata_cols);

  const int threads =
      options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<RayTracer> tracer;
  arena.execute([&] { tracer = std::make_unique<RayTracer>(scene.meshes, threads); });
  const auto t1 = std::chrono::steady_clock::now();

  const DirectLighting integrator(scene, *tracer, lighting);
  const scene::Camera& cam = scene.desc.camera;
  const conventions::CameraFrame camera =
      conventions::make_camera(cam.position, cam.target, cam.up, cam.fov_y_deg, width, height);

  image::Image out(width, height, 4);
  std::atomic<int64_t> pixels_done{0};
  std::mutex progress_mutex;
  double last_reported = -1.0;
  constexpr int kTile = 16;
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, height, kTile, 0, width, kTile),
        [&](const tbb::blocked_range2d<int>& r) {
          for (int y = r.rows().begin(); y < r.rows().end(); ++y) {
            for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
              Pcg32 rng = pixel_rng(options.seed, x, y, width);
              glm::dvec3 sum(0.0);
              int hits = 0;
              for (int k = 0; k < spp; ++k) {
                const int sy = k / strata_cols, sx = k % strata_cols;
                const glm::dvec2 j = rng.next_2d();
                const double px = x + (sx + j.x) / strata_cols;
                const double py = y + (sy + j.y) / strata_rows;
                const glm::dvec3 dir = conventions::camera_ray(camera, px, py);
                const DirectLighting::Result res = integrator.trace(camera.position, dir, rng);
                sum += res.radiance;
                hits += res.hit ? 1 : 0;
              }
              const glm::dvec3 mean = sum / double(spp);
              out.at(x, y, 0) = float(mean.x);
              out.at(x, y, 1) = float(mean.y);
              out.at(x, y, 2) = float(mean.z);
              out.at(x, y, 3) = float(double(hits) / spp);
            }
          }
          if (options.progress) {
            const int64_t tile = int64_t(r.rows().size()) * r.cols().size();
            const int64_t done = pixels_done.fetch_add(tile) + tile;
            const double frac = double(done) / (double(width) * height);
            std::lock_guard<std::mutex> lock(progress_mutex);
            if (frac > last_reported) {
              last_reported = frac;
              options.progress(frac);
            }
          }
        },
        tbb::simple_partitioner());
  });
  const auto t2 = std::chrono::steady_clock::now();
  if (stats) {
    stats->build_seconds = std::chrono::duration<double>(t1 - t0).count();
    stats->seconds = std::chrono::duration<double>(t2 - t1).count();
    stats->camera_samples = int64_t(width) * height * spp;
    stats->width = width;
    stats->height = height;
    stats->spp = spp;
    stats->threads = threads;
  }
  return out;
}

}  // namespace trillium::reference
