#include "pipeline/sweep/sh.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <variant>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <glm/geometric.hpp>

#include "format/conventions/camera.h"
#include "format/conventions/environment_mapping.h"
#include "pipeline/reference/integrator.h"
#include "pipeline/reference/surface.h"

namespace trillium::sweep {
namespace {

constexpr double kPi = conventions::kPi;

double factorial(int n) {
  double f = 1.0;
  for (int i = 2; i <= n; ++i) f *= i;
  return f;
}

double k_lm(int l, int m) {
  return std::sqrt((2.0 * l + 1.0) / (4.0 * kPi) * factorial(l - m) / factorial(l + m));
}

// Legendre polynomial P_l(x) by the three-term recurrence.
double legendre(int l, double x) {
  if (l == 0) return 1.0;
  double p0 = 1.0, p1 = x;
  for (int k = 2; k <= l; ++k) {
    const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
    p0 = p1;
    p1 = p2;
  }
  return p1;
}

// A small, fast, seedable generator (splitmix64) for the jitter.
struct SplitMix {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
};

void check_order(int order) {
  if (order < 1 || order > kMaxShOrder) {
    throw std::invalid_argument("spherical harmonics: order " + std::to_string(order) +
                                " outside 1.." + std::to_string(kMaxShOrder));
  }
}

}  // namespace

void sh_eval(int order, const glm::dvec3& d, double* out) {
  check_order(order);
  const double x = std::clamp(d.y, -1.0, 1.0);  // cos theta, +Y the pole
  const double phi = std::atan2(d.z, d.x);
  const double s = std::sqrt(std::max(0.0, 1.0 - x * x));
  // P_l^m for every l < order, m <= l, by the standard recurrences (no Condon-Shortley phase).
  double p[kMaxShOrder][kMaxShOrder] = {};
  double pmm = 1.0;
  for (int m = 0; m < order; ++m) {
    if (m > 0) pmm *= (2.0 * m - 1.0) * s;
    p[m][m] = pmm;
    if (m + 1 < order) p[m + 1][m] = x * (2.0 * m + 1.0) * pmm;
    for (int l = m + 2; l < order; ++l)
      p[l][m] = ((2.0 * l - 1.0) * x * p[l - 1][m] - (l + m - 1.0) * p[l - 2][m]) / (l - m);
  }
  for (int l = 0; l < order; ++l) {
    out[l * l + l] = k_lm(l, 0) * p[l][0];
    for (int m = 1; m <= l; ++m) {
      const double k = std::sqrt(2.0) * k_lm(l, m) * p[l][m];
      out[l * l + l + m] = k * std::cos(m * phi);
      out[l * l + l - m] = k * std::sin(m * phi);
    }
  }
}

std::vector<glm::dvec3> project_environment(const scene::Environment& env,
                                            const reference::Lighting& lighting, int order) {
  check_order(order);
  const int n = order * order;
  std::vector<glm::dvec3> c(size_t(n), glm::dvec3(0.0));
  std::vector<double> y(static_cast<size_t>(n));
  if (env.constant) c[0] += *env.constant * std::sqrt(4.0 * kPi);
  if (env.sun) {
    const double cr = std::cos(env.sun->angular_radius_deg * kPi / 180.0);
    sh_eval(order, glm::normalize(env.sun->direction), y.data());
    for (int l = 0; l < order; ++l) {
      const double cap =
          l == 0 ? 1.0 - cr : (legendre(l - 1, cr) - legendre(l + 1, cr)) / (2 * l + 1);
      const double zonal = 2.0 * kPi * k_lm(l, 0) * cap;
      const double scale = std::sqrt(4.0 * kPi / (2.0 * l + 1.0)) * zonal;
      for (int m = -l; m <= l; ++m)
        c[size_t(l * l + l + m)] += env.sun->radiance * scale * y[size_t(l * l + l + m)];
    }
  }
  if (const reference::EnvironmentMap* map = lighting.map()) {
    const int w = map->width(), h = map->height();
    for (int row = 0; row < h; ++row) {
      const double omega = conventions::equirect_texel_solid_angle(row, w, h);
      for (int col = 0; col < w; ++col) {
        // The lookup of world direction d is the map at R_y(phi) d, so the texel centre's world
        // direction is R_y(-phi) applied to the map direction.
        const glm::dvec3 dm = conventions::equirect_direction((col + 0.5) / w, (row + 0.5) / h);
        const glm::dvec3 d = conventions::rotate_y(dm, -env.rotation_deg);
        const glm::dvec3 radiance = map->texel_radiance(col, row);
        sh_eval(order, d, y.data());
        for (int i = 0; i < n; ++i) c[size_t(i)] += radiance * (omega * y[size_t(i)]);
      }
    }
  }
  return c;
}

void transfer_at(const pipeline::EmbreeScene& tracer, const glm::dvec3& position,
                 const glm::dvec3& shading_normal, const glm::dvec3& geometric_normal,
                 double offset, int order, int rays_per_side, bool shadows, uint64_t seed,
                 double* out) {
  check_order(order);
  const int n = order * order;
  std::fill(out, out + n, 0.0);
  const conventions::LocalFrame frame =
      conventions::make_local_frame(shading_normal, conventions::any_perpendicular(shading_normal));
  const glm::dvec3 origin = position + offset * geometric_normal;
  SplitMix rng{seed};
  double y[kMaxShOrder * kMaxShOrder];
  const int m = rays_per_side;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      // Malley: a uniform point of the unit disk (stratified in r^2 and angle) lifted to the
      // hemisphere gives density cos(theta) / pi.
      const double u1 = (i + rng.uniform()) / m, u2 = (j + rng.uniform()) / m;
      const double r = std::sqrt(u1), a = 2.0 * kPi * u2;
      const glm::dvec3 local(r * std::cos(a), r * std::sin(a), std::sqrt(std::max(0.0, 1.0 - u1)));
      const glm::dvec3 w = frame.to_world(local);
      if (shadows) {
        if (glm::dot(w, geometric_normal) <= 0.0) continue;
        if (tracer.occluded(origin, w)) continue;
      }
      sh_eval(order, w, y);
      for (int k = 0; k < n; ++k) out[k] += y[k];
    }
  }
  for (int k = 0; k < n; ++k) out[k] /= double(m) * m;
}

glm::dvec3 diffuse_albedo(const brdf::Brdf& b, bool* diffuse_only) {
  return std::visit(
      [&](const auto& model) -> glm::dvec3 {
        using T = std::decay_t<decltype(model)>;
        if constexpr (std::is_same_v<T, brdf::Lambert>) {
          return model.albedo;
        } else if constexpr (std::is_same_v<T, brdf::MetallicRoughness>) {
          *diffuse_only = true;
          return model.base_color() * (1.0 - model.metallic());
        } else {
          *diffuse_only = true;
          return model.kd();
        }
      },
      b.model());
}

TransferImage compute_transfer(const pipeline::LoadedScene& scene,
                               const reference::Lighting& lighting, const TransferOptions& o) {
  check_order(o.order);
  TransferImage t;
  t.width = o.width > 0 ? o.width : scene.desc.width;
  t.height = o.height > 0 ? o.height : scene.desc.height;
  t.order = o.order;
  const size_t pixels = size_t(t.width) * t.height;
  const int n = o.order * o.order;
  t.hit.assign(pixels, 0);
  t.albedo.assign(pixels, glm::vec3(0.0f));
  t.background.assign(pixels, glm::vec3(0.0f));
  t.transfer.assign(pixels * n, 0.0f);
  const int threads = o.threads > 0 ? o.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<pipeline::EmbreeScene> tracer;
  arena.execute([&] { tracer = std::make_unique<pipeline::EmbreeScene>(scene.meshes, threads); });
  const reference::DirectLighting integrator(scene, *tracer, lighting);
  const scene::Camera& cam = scene.desc.camera;
  const conventions::CameraFrame camera =
      conventions::make_camera(cam.position, cam.target, cam.up, cam.fov_y_deg, t.width, t.height);
  std::atomic<bool> diffuse_only{false};
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, t.height), [&](const tbb::blocked_range<int>& r) {
      double tr[kMaxShOrder * kMaxShOrder];
      for (int py = r.begin(); py < r.end(); ++py) {
        for (int px = 0; px < t.width; ++px) {
          const size_t p = size_t(py) * t.width + px;
          const glm::dvec3 dir = conventions::camera_ray(camera, px + 0.5, py + 0.5);
          const std::optional<pipeline::Hit> hit = tracer->intersect(camera.position, dir);
          if (!hit) {
            t.background[p] = glm::vec3(lighting.radiance(dir));
            continue;
          }
          const reference::SurfacePoint sp = reference::make_surface_point(scene, *hit, dir);
          bool partial = false;
          t.albedo[p] = glm::vec3(diffuse_albedo(sp.brdf, &partial));
          if (partial) diffuse_only = true;
          t.hit[p] = 1;
          transfer_at(*tracer, sp.position, sp.frame.n, sp.geometric_normal,
                      integrator.ray_offset(sp.position, *hit), o.order, o.rays_per_side, o.shadows,
                      0x5EEDull * 1000003ull + p, tr);
          for (int k = 0; k < n; ++k) t.transfer[p * n + k] = float(tr[k]);
        }
      }
    });
  });
  t.diffuse_only = diffuse_only;
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

image::Image shade(const TransferImage& t, const std::vector<glm::dvec3>& light, int order) {
  if (order > t.order || int(light.size()) < order * order)
    throw std::invalid_argument("shade: order above the transfer's or the lighting's");
  const int n = order * order, stride = t.order * t.order;
  std::vector<glm::vec3> l(light.begin(), light.begin() + n);
  image::Image out(t.width, t.height, 4);
  for (size_t p = 0; p < t.hit.size(); ++p) {
    glm::vec3 c(0.0f);
    if (t.hit[p]) {
      const float* tr = &t.transfer[p * stride];
      for (int k = 0; k < n; ++k) c += tr[k] * l[size_t(k)];
      c *= t.albedo[p];
    } else {
      c = t.background[p];
    }
    out.data[p * 4 + 0] = c.x;
    out.data[p * 4 + 1] = c.y;
    out.data[p * 4 + 2] = c.z;
    out.data[p * 4 + 3] = t.hit[p] ? 1.0f : 0.0f;
  }
  return out;
}

}  // namespace trillium::sweep
