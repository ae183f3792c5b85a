#include "pipeline/reference/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "format/conventions/camera.h"
#include "pipeline/raytrace/embree_scene.h"
#include "pipeline/reference/integrator.h"

namespace trillium::reference {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Per-pixel sums of samples [0, samples) of one seed's sequences.
struct Film {
  uint64_t seed = 0;
  uint32_t samples = 0;
  std::vector<glm::dvec3> sum;
  std::vector<uint32_t> hits;
};

// The mean of the films' samples: RGB radiance, A coverage.
image::Image resolve(int width, int height, const Film& a, const Film* b = nullptr) {
  image::Image out(width, height, 4);
  const double n = double(a.samples) + (b ? double(b->samples) : 0.0);
  for (size_t p = 0; p < a.sum.size(); ++p) {
    const glm::dvec3 sum = a.sum[p] + (b ? b->sum[p] : glm::dvec3(0.0));
    const double hits = double(a.hits[p]) + (b ? double(b->hits[p]) : 0.0);
    float* px = &out.data[p * 4];
    px[0] = float(sum.x / n);
    px[1] = float(sum.y / n);
    px[2] = float(sum.z / n);
    px[3] = float(hits / n);
  }
  return out;
}

// What every pass shares: the task arena, the BVH, the integrator and the camera.
class PassRunner {
 public:
  PassRunner(const pipeline::LoadedScene& scene, const Lighting& lighting,
             const RenderOptions& options)
      : width_(options.width > 0 ? options.width : scene.desc.width),
        height_(options.height > 0 ? options.height : scene.desc.height),
        threads_(options.threads > 0 ? options.threads : tbb::this_task_arena::max_concurrency()),
        sampler_(options.sampler),
        arena_(threads_) {
    if (width_ <= 0 || height_ <= 0) throw std::invalid_argument("render: empty image size");
    const auto t0 = Clock::now();
    arena_.execute(
        [&] { tracer_ = std::make_unique<pipeline::EmbreeScene>(scene.meshes, threads_); });
    build_seconds_ = seconds_between(t0, Clock::now());
    integrator_ = std::make_unique<DirectLighting>(scene, *tracer_, lighting);
    const scene::Camera& cam = scene.desc.camera;
    camera_ =
        conventions::make_camera(cam.position, cam.target, cam.up, cam.fov_y_deg, width_, height_);
  }

  int width() const { return width_; }
  int height() const { return height_; }
  size_t pixels() const { return size_t(width_) * height_; }
  int threads() const { return threads_; }
  double build_seconds() const { return build_seconds_; }

  Film new_film(uint64_t seed) const {
    Film f;
    f.seed = seed;
    f.sum.assign(pixels(), glm::dvec3(0.0));
    f.hits.assign(pixels(), 0);
    return f;
  }

  // Adds samples [film.samples, film.samples + count) of every pixel. strata_spp: the pixel
  // strata of kIndependent (0: none). progress gets the fraction of this pass done.
  void add(Film& film, uint32_t count, int strata_spp,
           const std::function<void(double)>& progress) {
    std::atomic<int64_t> pixels_done{0};
    std::mutex progress_mutex;
    double last_reported = -1.0;
    constexpr int kTile = 16;
    const uint32_t first = film.samples;
    arena_.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range2d<int>(0, height_, kTile, 0, width_, kTile),
          [&](const tbb::blocked_range2d<int>& r) {
            for (int y = r.rows().begin(); y < r.rows().end(); ++y)
              for (int x = r.cols().begin(); x < r.cols().end(); ++x)
                shade_pixel(film, x, y, first, count, strata_spp);
            if (!progress) return;
            const int64_t tile = int64_t(r.rows().size()) * r.cols().size();
            const int64_t done = pixels_done.fetch_add(tile) + tile;
            const double frac = double(done) / double(pixels());
            std::lock_guard<std::mutex> lock(progress_mutex);
            if (frac > last_reported) {
              last_reported = frac;
              progress(frac);
            }
          },
          tbb::simple_partitioner());
    });
    film.samples += count;
  }

 private:
  void shade_pixel(Film& film, int x, int y, uint32_t first, uint32_t count, int strata_spp) const {
    const size_t p = size_t(y) * width_ + x;
    PixelSampler sampler(sampler_, film.seed, p, strata_spp, first);
    glm::dvec3 sum(0.0);
    uint32_t hits = 0;
    for (uint32_t k = first; k < first + count; ++k) {
      const ShadeSample u = sampler.sample(k);
      const glm::dvec3 dir = conventions::camera_ray(camera_, x + u.pixel.x, y + u.pixel.y);
      const DirectLighting::Result res = integrator_->trace(camera_.position, dir, u);
      sum += res.radiance;
      hits += res.hit ? 1 : 0;
    }
    film.sum[p] += sum;
    film.hits[p] += hits;
  }

  int width_, height_, threads_;
  SamplerKind sampler_;
  tbb::task_arena arena_;
  std::unique_ptr<pipeline::EmbreeScene> tracer_;
  std::unique_ptr<DirectLighting> integrator_;
  conventions::CameraFrame camera_;
  double build_seconds_ = 0.0;
};

void fill_stats(const PassRunner& runner, double seconds, int spp, RenderStats* stats) {
  if (!stats) return;
  stats->build_seconds = runner.build_seconds();
  stats->seconds = seconds;
  stats->camera_samples = int64_t(runner.pixels()) * spp;
  stats->width = runner.width();
  stats->height = runner.height();
  stats->spp = spp;
  stats->threads = runner.threads();
}

// The next pass of render_to_noise, in samples per half: double what each half has, or less
// where the PSNR target (assuming noise variance ~ 1 / spp, which is pessimistic for Sobol
// points), the spp cap or the time left needs less. 0: stop.
uint32_t next_pass(const NoiseTarget& target, uint32_t per_half, double psnr_db,
                   double seconds_per_sample_pair, double elapsed) {
  double next = double(per_half);
  if (target.psnr_db > 0.0) {
    const double needed = double(per_half) * std::pow(10.0, (target.psnr_db - psnr_db) / 10.0);
    next = std::min(next, std::max(1.0, std::ceil(needed - double(per_half))));
  }
  next = std::min(next, std::floor(double(target.max_spp) / 2.0) - double(per_half));
  if (target.seconds > 0.0)
    next = std::min(next, std::floor((target.seconds - elapsed) / seconds_per_sample_pair));
  return next >= 1.0 ? uint32_t(next) : 0u;
}

}  // namespace

image::Image render(const pipeline::LoadedScene& scene, const Lighting& lighting,
                    const RenderOptions& options, RenderStats* stats) {
  if (options.spp <= 0) throw std::invalid_argument("render: spp must be positive");
  PassRunner runner(scene, lighting, options);
  Film film = runner.new_film(options.seed);
  const auto t0 = Clock::now();
  runner.add(film, uint32_t(options.spp), options.spp, options.progress);
  fill_stats(runner, seconds_between(t0, Clock::now()), options.spp, stats);
  return resolve(runner.width(), runner.height(), film);
}

NoiseEstimate estimate_noise(const image::Image& a, const image::Image& b,
                             const image::Image* mask) {
  if (a.width != b.width || a.height != b.height || a.channels != b.channels)
    throw std::invalid_argument("estimate_noise: the halves differ in size");
  if (mask && (mask->width != a.width || mask->height != a.height || mask->channels != 1))
    throw std::invalid_argument("estimate_noise: the mask is not a 1-channel image of its size");
  std::vector<float> values;
  double sd = 0.0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      if (a.channels == 4 && !(a.at(x, y, 3) > 0.0f && b.at(x, y, 3) > 0.0f)) continue;
      if (mask && !(mask->at(x, y, 0) > 0.5f)) continue;
      for (int c = 0; c < 3; ++c) {
        const double va = a.at(x, y, std::min(c, a.channels - 1));
        const double vb = b.at(x, y, std::min(c, b.channels - 1));
        sd += (va - vb) * (va - vb);
        values.push_back(float(0.5 * (va + vb)));
      }
    }
  NoiseEstimate e;
  e.values = values.size();
  if (values.empty()) return e;
  std::sort(values.begin(), values.end());
  // The 99.5th percentile, interpolated between order statistics as metrics.h does.
  const double pos = 0.995 * double(values.size() - 1);
  const size_t lo = size_t(pos);
  const size_t hi = std::min(lo + 1, values.size() - 1);
  e.peak = values[lo] + (pos - double(lo)) * (double(values[hi]) - values[lo]);
  e.rmse = std::sqrt(sd / double(values.size()) / 4.0);
  e.psnr_db = e.rmse > 0.0 ? 20.0 * std::log10(e.peak / e.rmse) : INFINITY;
  return e;
}

uint64_t half_seed(uint64_t seed) {
  return mix64(seed ^ 0x68616c6662ull);  // "halfb"
}

NoiseRender render_to_noise(const pipeline::LoadedScene& scene, const Lighting& lighting,
                            const RenderOptions& options, const NoiseTarget& target) {
  if (!(target.psnr_db > 0.0) && !(target.seconds > 0.0))
    throw std::invalid_argument("render_to_noise: give a PSNR target or a time budget");
  if (target.max_spp < 2) throw std::invalid_argument("render_to_noise: max_spp must be >= 2");
  PassRunner runner(scene, lighting, options);
  Film a = runner.new_film(options.seed), b = runner.new_film(half_seed(options.seed));
  NoiseRender out;
  const auto t0 = Clock::now();
  double reported = 0.0, pass_start = 0.0, pass_end = 0.0;
  // The fraction done: of the time budget, or of the samples the PSNR target is predicted to
  // need, whichever is further along; interpolated through each pass.
  auto report = [&](double pass_fraction) {
    if (!options.progress) return;
    double f = pass_start + (pass_end - pass_start) * pass_fraction;
    if (target.seconds > 0.0) f = std::max(f, seconds_between(t0, Clock::now()) / target.seconds);
    f = std::min(f, 1.0);
    if (f > reported) options.progress(reported = f);
  };
  uint32_t count = std::min<uint32_t>(4, uint32_t(target.max_spp / 2));
  // Samples per pixel the target is predicted to need (both halves); before the first estimate,
  // the first pass is drawn as 5% of the bar.
  double predicted = 40.0 * count;
  while (true) {
    if (target.psnr_db > 0.0) {
      const double spp_before = 2.0 * a.samples;
      pass_start = spp_before / predicted;
      pass_end = std::max(pass_start, std::min(1.0, (spp_before + 2.0 * count) / predicted));
    }
    runner.add(a, count, 0, [&](double f) { report(0.5 * f); });
    runner.add(b, count, 0, [&](double f) { report(0.5 + 0.5 * f); });
    ++out.passes;
    out.noise = estimate_noise(resolve(runner.width(), runner.height(), a),
                               resolve(runner.width(), runner.height(), b), target.mask);
    const double elapsed = seconds_between(t0, Clock::now());
    if (target.psnr_db > 0.0 && out.noise.psnr_db >= target.psnr_db) {
      out.reached = true;
      break;
    }
    const double spp = 2.0 * a.samples;
    predicted = std::max(spp, spp * std::pow(10.0, (target.psnr_db - out.noise.psnr_db) / 10.0));
    count = next_pass(target, a.samples, out.noise.psnr_db, elapsed / a.samples, elapsed);
    if (count == 0) break;
  }
  fill_stats(runner, seconds_between(t0, Clock::now()), int(2 * a.samples), &out.stats);
  out.image = resolve(runner.width(), runner.height(), a, &b);
  return out;
}

}  // namespace trillium::reference
