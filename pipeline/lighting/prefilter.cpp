#include "pipeline/lighting/prefilter.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

#include "format/container/half_float.h"
#include "format/conventions/environment_mapping.h"
#include "format/conventions/local_frame.h"
#include "format/conventions/octahedral_map.h"

namespace trillium::pipeline {
namespace {

constexpr double kPi = std::numbers::pi;

// The base texel (row-major) of an n x n map holding direction d.
uint32_t texel_of(int n, const glm::dvec3& d) {
  const glm::dvec2 uv = conventions::octahedral_uv(d);
  const int i = std::clamp(static_cast<int>(uv.x * n), 0, n - 1);
  const int j = std::clamp(static_cast<int>(uv.y * n), 0, n - 1);
  return uint32_t(j) * uint32_t(n) + uint32_t(i);
}

void splat(std::vector<glm::dvec3>& power, int n, const glm::dvec3& d, const glm::dvec3& p) {
  power[texel_of(n, d)] += p;
}

}  // namespace

double prefiltered_scale(double peak) {
  if (!(peak > double(format::kHalfMax))) return 1.0;
  return std::exp2(std::ceil(std::log2(peak / kScaledPeak)));
}

int default_base_size(const EnvironmentSource& env) {
  if (!env.map) return 256;
  const int want = std::max(64, env.map->width / 4);
  return std::clamp(static_cast<int>(std::bit_ceil(static_cast<unsigned>(want))), 64, 4096);
}

std::vector<glm::dvec3> octahedral_base_means(const EnvironmentSource& env, int n) {
  if (n < 1 || n > 8192 || (n & (n - 1)) != 0) {
    throw std::invalid_argument(
        fmt::format("prefiltered environment size {} is not a power of two in 1..8192", n));
  }
  const double texel_omega = conventions::octahedral_texel_solid_angle(n);
  const double texel_angle = std::sqrt(texel_omega);
  std::vector<glm::dvec3> power(size_t(n) * n, glm::dvec3(0.0));
  if (env.map) {
    const image::Image& m = *env.map;
    const int w = m.width, h = m.height;
    // Sub-patches at most an eighth of an octahedral texel across (at the equator; smaller
    // towards the poles, where equirectangular texels shrink in longitude).
    const double patch_angle = 2 * kPi / w;
    // No cap of 16 as before: a map coarser than the octahedral base (a 1 x 1 constant, a 16 x 8
    // map) then left most base texels empty (issue 7). w s stays ~14 base sizes, so the
    // sub-patch count is bounded by the base size, not the map (the cap only guards int range).
    const int s =
        std::clamp(static_cast<int>(std::ceil(8 * patch_angle / texel_angle)), 1, 1 << 14);
    // The sub-patch centres' longitudes are the same on every row: their cosines and sines once,
    // with conventions::equirect_direction's expressions, so every direction is bit-identical to
    // calling it (a 16k x 8k map has 2e9 sub-patches: the trigonometry dominated).
    std::vector<double> cos_phi(size_t(w) * s), sin_phi(size_t(w) * s);
    for (int x = 0; x < w; ++x) {
      for (int b = 0; b < s; ++b) {
        const double u = (x + (b + 0.5) / s) / w;
        const double phi = (u - 0.5) * 2.0 * kPi;
        cos_phi[size_t(x) * s + b] = std::cos(phi);
        sin_phi[size_t(x) * s + b] = std::sin(phi);
      }
    }
    std::vector<double> cos_theta(s), sin_theta(s);
    // Per row, the octahedral texel of every sub-patch is found in parallel, then the power is
    // added serially in the original order: the sums, and so the bytes, do not depend on the
    // thread count.
    std::vector<uint32_t> cell(size_t(w) * s * s);
    for (int y = 0; y < h; ++y) {
      const double z0 = std::cos(kPi * y / h), z1 = std::cos(kPi * (y + 1) / h);
      const double omega = conventions::equirect_texel_solid_angle(y, w, h) / (s * s);
      for (int a = 0; a < s; ++a) {
        const double cz = z0 + (z1 - z0) * (a + 0.5) / s;  // uniform in cos: equal solid angles
        const double theta = std::acos(std::clamp(cz, -1.0, 1.0)) / kPi * kPi;
        cos_theta[a] = std::cos(theta);
        sin_theta[a] = std::sin(theta);
      }
      tbb::parallel_for(tbb::blocked_range<int>(0, w, 512), [&](const tbb::blocked_range<int>& r) {
        for (int x = r.begin(); x < r.end(); ++x) {
          for (int a = 0; a < s; ++a) {
            for (int b = 0; b < s; ++b) {
              const size_t k = size_t(x) * s + b;
              const glm::dvec3 d(sin_theta[a] * cos_phi[k], cos_theta[a],
                                 sin_theta[a] * sin_phi[k]);
              cell[(size_t(x) * s + a) * s + b] = texel_of(n, d);
            }
          }
        }
      });
      for (int x = 0; x < w; ++x) {
        const glm::dvec3 l(m.at(x, y, 0), m.at(x, y, 1), m.at(x, y, 2));
        if (l == glm::dvec3(0.0)) continue;
        const glm::dvec3 p = l * omega;
        for (size_t c = size_t(x) * s * s; c < size_t(x + 1) * s * s; ++c) power[cell[c]] += p;
      }
    }
  }
  if (env.sun && env.sun->radiance != glm::dvec3(0.0)) {
    const auto& sun = *env.sun;
    const double spacing_per_k = sun.angular_radius * std::sqrt(kPi);
    const int k = std::clamp(static_cast<int>(std::ceil(4 * spacing_per_k / texel_angle)), 8, 2048);
    const double omega = sun.solid_angle() / (double(k) * k);
    const double cos_r = std::cos(sun.angular_radius);
    const glm::dvec3 t = conventions::any_perpendicular(sun.direction);
    const glm::dvec3 b = glm::cross(sun.direction, t);
    for (int a = 0; a < k; ++a) {
      const double cz = 1.0 - (a + 0.5) / k * (1.0 - cos_r);  // uniform in solid angle
      const double sz = std::sqrt(std::max(0.0, 1.0 - cz * cz));
      for (int c = 0; c < k; ++c) {
        const double phi = 2 * kPi * (c + 0.5) / k;
        const glm::dvec3 d = cz * sun.direction + sz * (std::cos(phi) * t + std::sin(phi) * b);
        splat(power, n, d, sun.radiance * omega);
      }
    }
  }
  std::vector<glm::dvec3> mean(power.size());
  for (size_t i = 0; i < power.size(); ++i) mean[i] = power[i] / texel_omega + env.constant;
  return mean;
}

std::vector<std::vector<glm::dvec3>> octahedral_mip_chain(std::vector<glm::dvec3> base, int n) {
  std::vector<std::vector<glm::dvec3>> chain;
  chain.push_back(std::move(base));
  for (int size = n / 2; size >= 1; size /= 2) {
    const std::vector<glm::dvec3>& fine = chain.back();
    const size_t f = 2 * size_t(size);
    std::vector<glm::dvec3> coarse(size_t(size) * size);
    for (int j = 0; j < size; ++j) {
      for (int i = 0; i < size; ++i) {
        coarse[size_t(j) * size + i] =
            0.25 * (fine[(2 * j) * f + 2 * i] + fine[(2 * j) * f + 2 * i + 1] +
                    fine[(2 * j + 1) * f + 2 * i] + fine[(2 * j + 1) * f + 2 * i + 1]);
      }
    }
    chain.push_back(std::move(coarse));
  }
  return chain;
}

format::PrefilteredEnvironment build_prefiltered(const EnvironmentSource& env,
                                                 const PrefilterOptions& opt) {
  const int n = opt.base_size > 0 ? opt.base_size : default_base_size(env);
  return encode_prefiltered(octahedral_mip_chain(octahedral_base_means(env, n), n), n, env.name);
}

format::PrefilteredEnvironment encode_prefiltered(const std::vector<std::vector<glm::dvec3>>& chain,
                                                  int n, const std::string& name) {
  format::PrefilteredEnvironment out;
  out.mapping = conventions::kOctahedralMappingName;
  out.base_size = static_cast<uint32_t>(n);
  out.mip_count = static_cast<uint32_t>(chain.size());
  double peak = 0.0;
  for (const auto& level : chain) {
    for (const glm::dvec3& v : level) {
      for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(v[c])) {
          throw std::invalid_argument(
              fmt::format("{}: prefiltered radiance {} is not finite", name, v[c]));
        }
        peak = std::max(peak, std::abs(v[c]));
      }
    }
  }
  out.scale = static_cast<float>(prefiltered_scale(peak));
  if (!std::isfinite(out.scale)) {
    throw std::invalid_argument(fmt::format(
        "{}: prefiltered radiance {} is beyond what the archive can scale", name, peak));
  }
  for (const auto& level : chain) {
    for (const glm::dvec3& v : level) {
      // A power-of-two scale divides exactly: the only rounding is float16's own.
      for (int c = 0; c < 3; ++c) {
        out.texels.push_back(glm::packHalf1x16(static_cast<float>(v[c] / out.scale)));
      }
    }
  }
  return out;
}

}  // namespace trillium::pipeline
