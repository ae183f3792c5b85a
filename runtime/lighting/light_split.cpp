#include "runtime/lighting/light_split.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include <glm/geometric.hpp>
#include <glm/gtc/packing.hpp>

#include "format/conventions/octahedral_map.h"

namespace trillium::lighting {
namespace {

constexpr double kFourPi = 12.566370614359172953850573533118;

double max_channel(const glm::vec3& v) {
  return std::max<double>(v.x, std::max<double>(v.y, v.z));
}

// The float16 value nearest to x (x >= 0), as a float.
float to_half_value(double x) {
  return glm::unpackHalf1x16(glm::packHalf1x16(static_cast<float>(x)));
}

// One gathered point before selection: a texel of some mip level with excess in it.
struct Gathered {
  size_t texel = 0;  // index within its level
  glm::dvec3 power{0.0};
  glm::dvec3 moment{0.0};  // sum of excess luminance x base texel direction
  double weight = 0.0;     // sum of excess luminance
};

// The excess of `level` m's texels: each sums the base texels it covers (2^m x 2^m).
std::vector<Gathered> gather(const std::vector<glm::vec3>& excess, int base, int m,
                             const std::vector<glm::dvec3>& directions) {
  const int n = std::max(base >> m, 1);
  const int step = base / n;
  const double omega = kFourPi / (double(base) * double(base));
  std::vector<Gathered> out;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      Gathered g;
      g.texel = size_t(j) * size_t(n) + size_t(i);
      bool any = false;
      for (int y = j * step; y < (j + 1) * step; ++y) {
        for (int x = i * step; x < (i + 1) * step; ++x) {
          const size_t b = size_t(y) * size_t(base) + size_t(x);
          const glm::vec3& e = excess[b];
          if (e == glm::vec3(0.0f)) continue;
          any = true;
          g.power += glm::dvec3(e) * omega;
          g.moment += directions[b] * (double(e.x) + double(e.y) + double(e.z));
          g.weight += double(e.x) + double(e.y) + double(e.z);
        }
      }
      if (any) out.push_back(g);
    }
  }
  return out;
}

// Base texels of mip texel `t` at level m.
template <class Visit>
void for_base_texels(int base, int m, size_t t, Visit&& visit) {
  const int n = std::max(base >> m, 1);
  const int step = base / n;
  const int i = int(t % size_t(n)), j = int(t / size_t(n));
  for (int y = j * step; y < (j + 1) * step; ++y) {
    for (int x = i * step; x < (i + 1) * step; ++x) visit(size_t(y) * size_t(base) + size_t(x));
  }
}

// Float16 chain (level-major, `levels` levels) from base texels that are float16 values
// already: the mip chain's 2 x 2 means, each rounded to float16.
std::vector<uint16_t> encode_chain(const std::vector<glm::vec3>& base_texels, int base,
                                   int levels) {
  const OctahedralMipChain chain = OctahedralMipChain::from_base(base, base_texels);
  std::vector<uint16_t> out;
  for (int m = 0; m < levels; ++m) {
    for (const glm::vec3& v : chain.level(m)) {
      out.push_back(glm::packHalf1x16(v.x));
      out.push_back(glm::packHalf1x16(v.y));
      out.push_back(glm::packHalf1x16(v.z));
    }
  }
  return out;
}

}  // namespace

std::vector<glm::vec3> mirror_below_horizon(std::span<const glm::vec3> base_texels, int base) {
  std::vector<glm::vec3> out(base_texels.begin(), base_texels.end());
  // Texel i's centre is at s = S / N with S = 2i + 1 - N (odd); below the horizon |s| + |t| > 1,
  // and the fold (|s|, |t|) -> (1 - |t|, 1 - |s|) keeps the signs (octahedral_map.h).
  for (int j = 0; j < base; ++j) {
    const int t = 2 * j + 1 - base;
    for (int i = 0; i < base; ++i) {
      const int s = 2 * i + 1 - base;
      if (std::abs(s) + std::abs(t) <= base) continue;
      const int s_mirror = (s < 0 ? -1 : 1) * (base - std::abs(t));
      const int t_mirror = (t < 0 ? -1 : 1) * (base - std::abs(s));
      const int i_mirror = (s_mirror + base - 1) / 2, j_mirror = (t_mirror + base - 1) / 2;
      out[size_t(j) * size_t(base) + size_t(i)] =
          base_texels[size_t(j_mirror) * size_t(base) + size_t(i_mirror)];
    }
  }
  return out;
}

glm::dvec3 base_integral(const OctahedralMipChain& chain) {
  const int n = chain.base_size();
  glm::dvec3 sum(0.0);
  for (const glm::vec3& v : chain.level(0)) sum += glm::dvec3(v);
  return sum * (kFourPi / (double(n) * double(n)));
}

std::vector<glm::vec4> SplitEnvironment::packed() const {
  std::vector<glm::vec4> out;
  out.reserve(1 + 2 * sources.size());
  out.emplace_back(remainder_total, float(sources.size()));
  for (const LightSource& s : sources) {
    out.emplace_back(s.direction, s.spread);
    out.emplace_back(s.power, 0.0f);
  }
  return out;
}

SplitEnvironment split_environment(const OctahedralMipChain& chain,
                                   const LightSplitOptions& options) {
  const int base = chain.base_size();
  const std::vector<glm::vec3>& texels = chain.level(0);
  SplitEnvironment s;
  s.cap = std::numeric_limits<float>::infinity();
  std::vector<glm::vec3> rem = texels;

  double mean = 0.0;
  for (const glm::vec3& v : texels) mean += max_channel(v);
  mean /= double(texels.size());
  const float cap = to_half_value(options.cap_over_mean * mean);
  const int max_sources = std::min(options.max_sources, kMaxLightSources);
  if (max_sources > 0 && cap > 0.0f && std::isfinite(cap) && std::isnormal(cap)) {
    std::vector<glm::vec3> excess(texels.size(), glm::vec3(0.0f));
    bool any = false;
    for (size_t t = 0; t < texels.size(); ++t) {
      const glm::vec3 r = glm::min(texels[t], glm::vec3(cap));
      excess[t] = texels[t] - r;  // exact: both are float16 values of similar size
      rem[t] = r;
      any = any || excess[t] != glm::vec3(0.0f);
    }
    if (any) {
      std::vector<glm::dvec3> directions(texels.size());
      for (int j = 0; j < base; ++j) {
        for (int i = 0; i < base; ++i) {
          directions[size_t(j) * size_t(base) + size_t(i)] = conventions::octahedral_direction(
              glm::dvec2((i + 0.5) / double(base), (j + 0.5) / double(base)));
        }
      }
      const int coarsest = std::clamp(options.coarsest_source_level, 0, chain.levels() - 1);
      int m = 0;
      std::vector<Gathered> points = gather(excess, base, 0, directions);
      while (int(points.size()) > max_sources && m < coarsest) {
        ++m;
        points = gather(excess, base, m, directions);
      }
      if (int(points.size()) > max_sources) {
        // Keep the brightest; the rest goes back into the remainder, texel by texel.
        std::stable_sort(points.begin(), points.end(), [](const Gathered& a, const Gathered& b) {
          return a.power.x + a.power.y + a.power.z > b.power.x + b.power.y + b.power.z;
        });
        for (size_t p = size_t(max_sources); p < points.size(); ++p) {
          for_base_texels(base, m, points[p].texel, [&](size_t b) { rem[b] = texels[b]; });
        }
        points.resize(size_t(max_sources));
        std::sort(points.begin(), points.end(),
                  [](const Gathered& a, const Gathered& b) { return a.texel < b.texel; });
      }
      s.cap = cap;
      s.source_level = m;
      // Base texels are constant-radiance patches: cut each into k x k equal-area points (the map
      // is equal-area) when the budget allows, so that a leaf edge crossing a texel shares its
      // power to within 1 / k of the texel. Coarser texels keep their excess-weighted centroid.
      const int k =
          m == 0 ? std::clamp(int(std::sqrt(double(max_sources) / double(points.size()))), 1, 4)
                 : 1;
      s.source_subdivision = k;
      // A base texel's own extent as a spread: a patch of solid angle w is about a disk of radius
      // sqrt(w / pi), whose (r / 2)^2 is w / (4 pi).
      const double texel_spread = 1.0 / (double(base) * double(base) * double(k * k));
      for (const Gathered& g : points) {
        if (k == 1) {
          // Directions spread about their mean with 1 - |mean| = E[theta^2] / 2, and a disk of
          // radius r has E[theta^2] = r^2 / 2: so (r / 2)^2 = 1 - |mean|.
          const double resultant = glm::length(g.moment) / g.weight;
          const float spread = float(std::max(0.0, 1.0 - resultant) + texel_spread);
          s.sources.push_back({glm::vec3(glm::normalize(g.moment)), glm::vec3(g.power), spread});
          s.source_total += glm::dvec3(s.sources.back().power);
          continue;
        }
        const int i = int(g.texel % size_t(base)), j = int(g.texel / size_t(base));
        const glm::vec3 power(g.power / double(k * k));
        for (int b = 0; b < k; ++b) {
          for (int a = 0; a < k; ++a) {
            const glm::dvec2 uv((i + (a + 0.5) / k) / double(base),
                                (j + (b + 0.5) / k) / double(base));
            s.sources.push_back(
                {glm::vec3(conventions::octahedral_direction(uv)), power, float(texel_spread)});
            s.source_total += glm::dvec3(power);
          }
        }
      }
    }
  }
  s.remainder_halves = encode_chain(rem, base, chain.levels());
  s.remainder = OctahedralMipChain::from_half(base, chain.levels(), s.remainder_halves);
  s.remainder_total = glm::vec3(base_integral(s.remainder));
  s.remainder_above_halves = encode_chain(mirror_below_horizon(rem, base), base, chain.levels());
  s.remainder_above = OctahedralMipChain::from_half(base, chain.levels(), s.remainder_above_halves);
  return s;
}

}  // namespace trillium::lighting
