#include "runtime/lighting/irradiance_map.h"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>
#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

#include "format/conventions/octahedral_map.h"

namespace trillium::lighting {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct WeightedTexel {
  glm::dvec3 direction;
  glm::dvec3 radiance_times_solid_angle;
};

// R's texels at the finest level of at most kIrradianceSource texels a side, with their power
// (radiance x solid angle); zero texels are left out.
std::vector<WeightedTexel> remainder_texels(const OctahedralMipChain& r) {
  int level = 0;
  while (level + 1 < r.levels() && r.size(level) > kIrradianceSource) ++level;
  const int n = r.size(level);
  const double omega = conventions::octahedral_texel_solid_angle(n);
  std::vector<WeightedTexel> out;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const glm::vec3 v = r.level(level)[size_t(j) * size_t(n) + size_t(i)];
      if (v == glm::vec3(0.0f)) continue;
      const glm::dvec2 uv((i + 0.5) / n, (j + 0.5) / n);
      out.push_back({conventions::octahedral_direction(uv), glm::dvec3(v) * omega});
    }
  }
  return out;
}

}  // namespace

std::vector<uint16_t> remainder_irradiance(const SplitEnvironment& split, int size) {
  std::vector<uint16_t> out(3 * size_t(size) * size_t(size), 0);
  if (split.remainder.levels() == 0) return out;
  const std::vector<WeightedTexel> texels = remainder_texels(split.remainder);
  tbb::parallel_for(0, size, [&](int j) {
    for (int i = 0; i < size; ++i) {
      const glm::dvec3 n =
          conventions::octahedral_direction(glm::dvec2((i + 0.5) / size, (j + 0.5) / size));
      glm::dvec3 e(0.0);
      for (const WeightedTexel& t : texels) {
        const double c = glm::dot(n, t.direction);
        if (c > 0.0) e += t.radiance_times_solid_angle * c;
      }
      e /= kPi;
      const size_t at = 3 * (size_t(j) * size_t(size) + size_t(i));
      for (int k = 0; k < 3; ++k) out[at + size_t(k)] = glm::packHalf1x16(float(e[k]));
    }
  });
  return out;
}

}  // namespace trillium::lighting
